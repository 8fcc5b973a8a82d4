// The DRR's source/detector set-up (core/perspective_projection.h) from a C-arm geometry
// (geometry/carm_geometry.h), so that the GPU DRR, the CPU reference and project() all see the
// same rays: the ray from the source through the centre of detector pixel (u, v) is exactly the
// set of world points that project() maps to (u, v), calibration deviations included.
#pragma once

#include "core/perspective_projection.h"
#include "geometry/carm_geometry.h"

namespace af::render {

// source = geometry.sourceWorld; pixel (0, 0) centre = pixelToDetectorPointWorld(g, {0, 0});
// du = detectorUWorld * pitch.u, dv = detectorVWorld * pitch.v.
PerspectiveProjection perspectiveFromCarm(const geometry::CarmGeometry& geometry, double stepMm);

}  // namespace af::render

// Frame helpers shared by the trace tool, its soak and the viewer: reduced-resolution moving frames,
// the C-arm geometry at a resolution divisor, and the process's resident memory.
#pragma once

#include "core/fluoro_reference.h"
#include "core/image.h"
#include "geometry/carm_geometry.h"
#include "render/fusion_renderer.h"

namespace af::app {

// Resident set size in MiB (Linux /proc), for the flat-memory checks; -1 when unreadable.
double residentMiB();

// The pose's geometry with the detector at 1/factor of its pixels (same field of view).
geometry::CarmGeometry geometryFor(const geometry::CarmPose& pose, int factor);

// Renders the moving frame at 1/factor resolution and brings it back to the detector grid.
Result<render::FusionFrame> renderReduced(render::FusionRenderer& reduced, const geometry::CarmPose& pose, int factor,
                                          const Image& fluoroFull, const FluoroBlendSettings& blend, int width, int height);

}  // namespace af::app

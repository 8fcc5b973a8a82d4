#include "render/drr_geometry.h"

namespace af::render {

PerspectiveProjection perspectiveFromCarm(const geometry::CarmGeometry& g, double stepMm) {
  PerspectiveProjection p;
  p.width = g.widthPx;
  p.height = g.heightPx;
  p.sourceMm = g.sourceWorld;
  // pixelToDetectorPointWorld rather than rebuilding the origin from the centre, so the
  // principal-point offset and calibration shifts are taken from the one place that defines them.
  p.pixelOriginMm = geometry::pixelToDetectorPointWorld(g, {0.0, 0.0});
  p.duMm = g.detectorUWorld * g.pixelPitchMm.x;
  p.dvMm = g.detectorVWorld * g.pixelPitchMm.y;
  p.stepMm = stepMm;
  return p;
}

}  // namespace af::render

#include "apps/session/frame_helpers.h"

#include <fstream>
#include <stdexcept>
#include <string>

#include "core/image_resample.h"

namespace af::app {

double residentMiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1.0;
}

geometry::CarmGeometry geometryFor(const geometry::CarmPose& pose, int factor) {
  geometry::CarmPose p = pose;
  p.detectorWidthPx /= factor;
  p.detectorHeightPx /= factor;
  p.pixelPitchMm *= double(factor);
  auto g = geometry::computeCarmGeometry(p);
  if (!g.ok()) throw std::runtime_error("scripted C-arm pose: " + g.error().message);
  return std::move(g).value();
}

Result<render::FusionFrame> renderReduced(render::FusionRenderer& reduced, const geometry::CarmPose& pose, int factor,
                                          const Image& fluoroFull, const FluoroBlendSettings& blend, int width, int height) {
  const Image fluoroSmall = downsampleBox(fluoroFull, factor);
  AF_ASSIGN(render::FusionFrame frame, reduced.render(geometryFor(pose, factor), &fluoroSmall, blend, true, true));
  frame.rgb = upsampleBilinear(frame.rgb, width, height);
  return frame;
}

}  // namespace af::app

#include "apps/session/frame_helpers.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "apps/session/phantom_session.h"
#include "core/image_resample.h"
#include "vk/vk_check.h"

namespace af::app {

Result<std::unique_ptr<render::FusionRenderer>> makeLayerRenderer(const vk::Context& ctx, const Mesh& mesh,
                                                                  const Mesh& previewMesh, render::SoftTissueLayer layer,
                                                                  int width, int height, int factor,
                                                                  double movingSamplesPerVoxel) {
  AF_ASSIGN(auto r, render::FusionRenderer::create(ctx, width / factor, height / factor));
  AF_TRY(r->setMesh(factor == 1 ? &mesh : &previewMesh));
  if (factor != 1) layer.samplesPerVoxel = movingSamplesPerVoxel;
  AF_TRY(r->setSoftTissue(&layer));
  return r;
}

Result<std::unique_ptr<render::FusionRenderer>> makeSessionRenderer(const vk::Context& ctx, const PhantomSession& s,
                                                                    int width, int height, int factor,
                                                                    double movingSamplesPerVoxel) {
  return makeLayerRenderer(ctx, s.vessels.mesh, s.previewMesh, s.softTissueLayer(), width, height, factor,
                           movingSamplesPerVoxel);
}

Result<std::vector<Image>> simulateFluoroFrames(PhantomSession& s, int count) {
  std::vector<Image> frames;
  for (int i = 0; i < count; ++i) {
    AF_ASSIGN(auto simulated, s.fluoro->simulate(i));
    frames.push_back(std::move(simulated.frame.image));
  }
  return frames;
}

void FaultInjectionOptions::addTo(CLI::App& app, const std::string& fromWhen, bool liveKinds) {
  app.add_option("--inject-fault-after", after, "testing: fail the N-th Vulkan call " + fromWhen)
      ->check(CLI::Range(1, 1000000));
  std::vector<std::string> names = {"device_lost", "out_of_device_memory", "out_of_host_memory"};
  if (!liveKinds) {
    app.add_option("--inject-fault", kinds, "testing: the injected failure")->check(CLI::IsMember(names))->expected(1);
    return;
  }
  for (const char* layer : {"shader_build", "mesh_load", "volume_load"}) names.push_back(layer);
  app.add_option("--inject-fault", kinds,
                 "testing: the failures injected into the running session, one after the other (comma-separated)")
      ->check(CLI::IsMember(names))
      ->delimiter(',');
}

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = int(v.size());
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, size_t(std::floor(q * double(v.size() - 1) + 0.5)))]; };
  p.p50 = at(0.50);
  p.p95 = at(0.95);
  p.p99 = at(0.99);
  p.max = v.back();
  return p;
}

double residentMiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1.0;
}

geometry::CarmGeometry geometryFor(const geometry::CarmPose& pose, int factor,
                                   const geometry::CalibrationTable* calibration) {
  geometry::CarmPose p = pose;
  p.detectorWidthPx /= factor;
  p.detectorHeightPx /= factor;
  p.pixelPitchMm *= double(factor);
  auto g = geometry::computeCarmGeometry(p, calibration);
  if (!g.ok()) throw std::runtime_error("scripted C-arm pose: " + g.error().message);
  return std::move(g).value();
}

Result<render::FusionFrame> renderReduced(render::FusionRenderer& reduced, const geometry::CarmPose& pose, int factor,
                                          const Image& fluoroFull, const FluoroBlendSettings& blend, int width, int height,
                                          const geometry::CalibrationTable* calibration) {
  const Image fluoroSmall = downsampleBox(fluoroFull, factor);
  AF_ASSIGN(render::FusionFrame frame,
            reduced.render(geometryFor(pose, factor, calibration), &fluoroSmall, blend, true, true));
  frame.rgb = upsampleBilinear(frame.rgb, width, height);
  return frame;
}

namespace {
// Whether pixel (x, y) of a width x height frame is in the stripes' border, and amber there.
struct StripePixel {
  bool border, amber;
};
StripePixel stripeAt(int x, int y, int width, int height) {
  const int border = std::max(4, std::min(width, height) / 40);
  const int stripe = 2 * border;
  const int edge = std::min({x, y, width - 1 - x, height - 1 - y});
  return {edge < border, ((x + y) / stripe) % 2 == 0};
}
}  // namespace

void markUnconfirmedRegistration(std::vector<uint8_t>& rgba8, int width, int height) {
  if (width <= 0 || height <= 0 || rgba8.size() < size_t(width) * size_t(height) * 4) return;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const StripePixel p = stripeAt(x, y, width, height);
      if (!p.border) continue;
      uint8_t* px = &rgba8[(size_t(y) * size_t(width) + size_t(x)) * 4];
      px[0] = p.amber ? 255 : 0;
      px[1] = p.amber ? 179 : 0;
      px[2] = 0;
    }
}

Image imageOfRgba8(const std::vector<uint8_t>& rgba8, int width, int height) {
  Image out(width, height, 3);
  for (size_t i = 0, n = size_t(width) * size_t(height); i < n; ++i)
    for (size_t c = 0; c < 3; ++c) out.pixels[i * 3 + c] = float(rgba8[i * 4 + c]) / 255.0f;
  return out;
}

void markUnconfirmedRegistration(Image& rgb) {
  if (rgb.channels < 3 || rgb.width <= 0 || rgb.height <= 0) return;
  const int border = std::max(4, std::min(rgb.width, rgb.height) / 40);
  const int stripe = 2 * border;
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      const int edge = std::min({x, y, rgb.width - 1 - x, rgb.height - 1 - y});
      if (edge >= border) continue;
      const bool amber = ((x + y) / stripe) % 2 == 0;
      rgb.at(x, y, 0) = amber ? 1.0f : 0.0f;
      rgb.at(x, y, 1) = amber ? 0.7f : 0.0f;
      rgb.at(x, y, 2) = 0.0f;
    }
}

}  // namespace af::app

// Benchmark: the endoscopic view (virtual angioscopy, issue 16) inside a vessel, run time against
// error. From one eye, W x H, the angioscopy preset of the volume: the full-resolution still frame
// (uniform and adaptive sampling, ray casting and slicing, shaded), zoom rendering (of the
// defaults: uniform ray casting) at fixed
// scales, and zoom rendering under its controller at --target-fps while the eye advances 0.2 mm
// per frame (p50/p95 and the scale it settles at). Each first frame is scored against the CPU
// reference in double at a fine uniform step from the same eye (PSNR in dB on 8-bit RGB).
//   build/tools/bench/bench_angioscopy --in VOLUME --out DIR --eye X Y Z --dir X Y Z [--up X Y Z]
//       [--fov-deg 80] [--width 512 --height 512] [--frames 20] [--reference-step-factor 0.25]
// Writes DIR/results.json, DIR/reference.png, DIR/<label>.png, DIR/tf.json (for the VTK peer:
// tools/bench/vtk_volume_render.py --eye E --center E+D --tf DIR/tf.json).
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "angioscopy/angioscopy_preset.h"
#include "angioscopy/interactive_view.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "io/volume_reader.h"
#include "render/reference/reference_ray_caster.h"
#include "tools/bench/image_score.h"
#include "vk/context.h"

using namespace af;

int main(int argc, char** argv) {
  CLI::App app{"virtual angioscopy: run time against error"};
  std::string in, out;
  std::vector<double> eye, dir, up{0.0, 1.0, 0.0};
  double fovDeg = 80.0, referenceStepFactor = 0.25, targetFps = 30.0;
  int width = 512, height = 512, frames = 20;
  std::string only;
  app.add_option("--in", in)->required();
  app.add_option("--out", out)->required();
  app.add_option("--eye", eye)->expected(3)->required();
  app.add_option("--dir", dir)->expected(3)->required();
  app.add_option("--up", up)->expected(3);
  app.add_option("--fov-deg", fovDeg);
  app.add_option("--width", width)->check(CLI::Range(16, 4096));
  app.add_option("--height", height)->check(CLI::Range(16, 4096));
  app.add_option("--frames", frames)->check(CLI::Range(2, 1000));
  app.add_option("--target-fps", targetFps)->check(CLI::Range(1.0, 500.0));
  app.add_option("--reference-step-factor", referenceStepFactor, "reference step as a fraction of the default step")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--only", only, "run only the rows whose label contains this text");
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(out);
  auto volume = io::readVolume(in);
  if (!volume.ok()) {
    std::cerr << "bench_angioscopy: " << volume.error().message << "\n";
    return 1;
  }
  geometry::PinholeParams params;
  params.eyeMm = Vec3(eye[0], eye[1], eye[2]);
  params.direction = Vec3(dir[0], dir[1], dir[2]);
  params.up = Vec3(up[0], up[1], up[2]);
  params.fovDeg = fovDeg;
  params.width = width;
  params.height = height;
  params.nearMm = 0.1;
  const geometry::PinholeCamera camera = geometry::PinholeCamera::create(params).value();
  const render::TransferPreset preset = angioscopy::angioscopyTransferPreset(*volume).value();
  {
    std::ofstream tf(out + "/tf.json");
    tf << preset.transferFunction.toJson().dump(1) << "\n";
  }
  const render::VolumeRenderSettings base = angioscopy::angioscopySettings(*volume, preset);

  // The ground truth: uniform fine sampling, no early termination, in double.
  render::VolumeRenderSettings refSettings = base;
  refSettings.adaptive.enabled = false;
  refSettings.stepMm = referenceStepFactor * base.stepMm;
  refSettings.earlyTerminationTransmittance = 0.0;
  const auto refStart = std::chrono::steady_clock::now();
  const Image reference = render::reference::referenceVolumeRender(*volume, camera, refSettings, width, height).value();
  const double referenceMs = millisecondsSince(refStart);
  (void)io::writePng(bench::rgbOf(reference), out + "/reference.png", {0.0, 1.0}, 8);
  render::VolumeRenderSettings shadedRefSettings = refSettings;
  shadedRefSettings.shading = true;
  const bool wantShaded = only.empty() || std::string("still_shaded").find(only) != std::string::npos;
  const Image shadedReference =
      wantShaded ? render::reference::referenceVolumeRender(*volume, camera, shadedRefSettings, width, height).value()
                 : Image();

  auto ctx = vk::Context::create({});
  if (!ctx.ok()) {
    std::cerr << "bench_angioscopy: " << ctx.error().message << "\n";
    return 1;
  }
  auto renderer = render::VolumeRenderer::create(**ctx).value();
  if (!renderer->setVolume(*volume).ok()) return 1;
  angioscopy::ZoomPolicy policy;
  policy.targetFrameMs = 1000.0 / targetFps;
  auto view = angioscopy::InteractiveView::create(**ctx, *renderer, width, height, policy).value();

  struct Row {
    std::string label;
    render::VolumeRenderSettings settings;
    double scale;  // 0: the controller
  };
  std::vector<Row> rows;
  // base: the angioscopy defaults (uniform ray casting); adaptive: the same on the adaptive lattice.
  render::VolumeRenderSettings uniform = base;
  render::VolumeRenderSettings adaptive = base;
  adaptive.adaptive.enabled = true;
  render::VolumeRenderSettings shaded = base;
  shaded.shading = true;
  render::VolumeRenderSettings slicing = adaptive;
  slicing.method = render::RenderMethod::Slicing;
  render::VolumeRenderSettings slicingUniform = uniform;
  slicingUniform.method = render::RenderMethod::Slicing;
  rows.push_back({"still_uniform", uniform, 1.0});
  rows.push_back({"still_adaptive", adaptive, 1.0});
  // The adaptive lattice's knobs: full resolution to A mm, spacing at most F steps.
  for (const auto& [nearMm, factor] : std::vector<std::pair<double, double>>{{5.0, 2.0}, {5.0, 4.0}, {20.0, 4.0}, {10.0, 8.0}}) {
    render::VolumeRenderSettings a = adaptive;
    a.adaptive.fullResolutionMm = nearMm;
    a.adaptive.maxStepMm = factor * base.stepMm;
    rows.push_back({"still_adaptive_a" + std::to_string(int(nearMm)) + "_x" + std::to_string(int(factor)), a, 1.0});
  }
  rows.push_back({"still_shaded", shaded, 1.0});
  rows.push_back({"still_slicing_uniform", slicingUniform, 1.0});
  rows.push_back({"still_slicing_adaptive", slicing, 1.0});
  for (double sc : {0.5, 0.35, 0.25}) rows.push_back({"zoom_" + std::to_string(int(sc * 100)), base, sc});
  rows.push_back({"interactive_controller", base, 0.0});

  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  const Vec3 advance = 0.2 * glm::normalize(params.direction);
  for (const Row& row : rows) {
    if (!only.empty() && row.label.find(only) == std::string::npos) continue;
    // Warm-up: pipelines and classification for these settings.
    (void)view->renderAtScale(camera, row.settings, row.scale > 0.0 ? row.scale : 1.0, false).value();
    std::vector<double> ms, scales;
    Image first;
    for (int f = 0; f < frames; ++f) {
      geometry::PinholeParams p = params;
      p.eyeMm += double(f) * advance;
      const geometry::PinholeCamera cam = geometry::PinholeCamera::create(p).value();
      const auto started = std::chrono::steady_clock::now();
      angioscopy::ViewFrame fr = row.scale > 0.0 ? view->renderAtScale(cam, row.settings, row.scale, f == 0).value()
                                                 : view->renderFrame(cam, row.settings, true, false).value();
      ms.push_back(millisecondsSince(started));
      scales.push_back(fr.scale);
      if (f == 0) first = std::move(fr.rgba);
    }
    if (row.scale == 0.0) {  // the settled scale, scored from the first position
      first = view->renderAtScale(camera, row.settings, scales.back(), true).value().rgba;
    }
    const bench::Score e = bench::score(first, row.settings.shading ? shadedReference : reference);
    (void)io::writePng(bench::rgbOf(first), out + "/" + row.label + ".png", {0.0, 1.0}, 8);
    double meanScale = 0.0;
    for (double s : scales) meanScale += s / double(scales.size());
    nlohmann::ordered_json j;
    j["label"] = row.label;
    j["method"] = row.settings.method == render::RenderMethod::Slicing ? "slicing" : "raycast";
    j["adaptive"] = row.settings.adaptive.enabled;
    j["shading"] = row.settings.shading;
    j["step_mm"] = row.settings.stepMm;
    j["p50_ms"] = bench::percentile(ms, 0.5);
    j["p95_ms"] = bench::percentile(ms, 0.95);
    j["fps"] = 1000.0 / bench::percentile(ms, 0.5);
    j["mean_scale"] = meanScale;
    j["last_scale"] = scales.back();
    j["psnr_db"] = e.psnrDb;
    j["rmse"] = e.rmse;
    results.push_back(j);
    std::cerr << row.label << ": p50 " << j["p50_ms"] << " ms, scale " << scales.back() << ", " << e.psnrDb << " dB\n";
  }
  nlohmann::ordered_json doc;
  doc["volume"] = in;
  doc["eye_mm"] = eye;
  doc["dir"] = dir;
  doc["fov_deg"] = fovDeg;
  doc["width"] = width;
  doc["height"] = height;
  doc["frames"] = frames;
  doc["target_fps"] = targetFps;
  doc["tf"] = preset.name;
  doc["reference_step_mm"] = refSettings.stepMm;
  doc["reference_cpu_ms"] = referenceMs;
  doc["device"] = (*ctx)->deviceName();
  doc["rows"] = results;
  std::ofstream(out + "/results.json") << doc.dump(1) << "\n";
  std::cout << doc.dump() << "\n";
  return 0;
}

// Benchmark: the volume renderer's run time against its error (seed 001's evaluation). For one
// volume at W x H from the orbit camera's full view, every method and setting (step,
// classification, interpolation, skipping, ray casting vs slicing) renders --frames frames while
// the camera turns 1 degree per frame; the first frame is scored against the CPU reference in
// double at a very fine step (PSNR in dB on 8-bit RGB, RMSE in 8-bit units). Writes
//   OUT/time_error.csv   label,group,ms_per_frame,psnr_db,rmse  (tools/bench/plot_time_error.py)
//   OUT/results.json     every row with its samples, skipping and settings
//   OUT/reference_<mode>.png, OUT/<mode>_<setting>.png, OUT/tf.json (the transfer function used,
//   for the VTK peer: tools/bench/vtk_volume_render.py --tf OUT/tf.json)
//   build/tools/bench/bench_volume_render --in VOLUME --out DIR [--label NAME] [--width 512]
//       [--height 512] [--frames 10] [--reference-step-mm 0.05] [--modes dvr,mip,iso,dvr2d] [--quick]
//       [--widgets TF.json] [--tf PRESET|TF.json] [--steps 0.25,0.5,1,2] [--sweep]
//       [--iso-reference-step-mm 0.02] [--iso-search 0.05,0.2]
// Iso is scored against a reference of its own step: at 0.05 mm the plain lattice still steps
// over the chords of rays grazing thin vessels (46.4 dB from the 0.02 mm reference on
// avm_angio). Each iso step renders plain and with the search between samples at every
// --iso-search value (render_settings.h, isoRefineStepMm).
// --sweep renders only the ray caster's post- and pre-integrated rows at each step (DVR) or the
// ray caster at each step (other modes): the rows that choose a preset's default settings.
// Mode dvr2d is DVR with the 2-D transfer function of --widgets (render/transfer_widgets.h; its
// 1-D part and widgets, shaded, post-classification: the only classification widgets take).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/timing.h"
#include "tools/bench/image_score.h"
#include "geometry/camera.h"
#include "io/image_io.h"
#include "io/volume_reader.h"
#include "render/reference/reference_ray_caster.h"
#include "render/volume/tf_presets.h"
#include "render/volume/target_ops.h"
#include "render/volume/volume_renderer.h"
#include "segmentation/thresholds.h"
#include "vk/context.h"

using namespace af;
using af::bench::percentile;
using af::bench::rgbOf;
using af::bench::score;
using af::bench::Score;
using render::Classification;
using render::CompositeMode;
using render::Interpolation;

namespace {

struct Config {
  std::string group, label;
  render::VolumeRenderSettings settings;
  double zoomScale = 1.0;  // < 1: rendered at this fraction of W x H, enlarged bicubically (zoom rendering)
};

// The comma-separated items of a list option, empty ones included (each option decides on those).
std::vector<std::string> listItems(const std::string& text) {
  std::vector<std::string> items;
  for (std::stringstream ss(text); ss.good();) {
    std::string item;
    std::getline(ss, item, ',');
    items.push_back(item);
  }
  return items;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"volume renderer: run time against error"};
  std::string in, out, label = "volume", modesText = "dvr,mip,iso";
  int width = 512, height = 512, frames = 10;
  double referenceStep = 0.05, isoReferenceStep = 0.02;
  std::string isoSearchText = "0.05,0.2";
  bool quick = false, sweep = false;
  std::string widgetsFile, tfName = "auto", stepsText;
  app.add_option("--in", in, "volume")->required();
  app.add_option("--out", out, "output folder")->required();
  app.add_option("--label", label, "name of the volume in the results");
  app.add_option("--width", width)->check(CLI::Range(8, 4096));
  app.add_option("--height", height)->check(CLI::Range(8, 4096));
  app.add_option("--frames", frames, "frames per setting (1 degree per frame)")->check(CLI::Range(1, 1000));
  app.add_option("--reference-step-mm", referenceStep, "step of the CPU reference")->check(CLI::Range(0.005, 1.0));
  app.add_option("--iso-reference-step-mm", isoReferenceStep, "step of the iso reference")->check(CLI::Range(0.005, 1.0));
  app.add_option("--iso-search", isoSearchText, "comma-separated shortest intervals of the iso search, mm (rows per step)");
  app.add_option("--modes", modesText, "comma-separated: dvr, mip, iso");
  app.add_flag("--quick", quick, "fewer settings (a smoke run)");
  app.add_flag("--sweep", sweep, "only the ray caster's rows per step (choosing preset defaults)");
  app.add_option("--tf", tfName, "transfer function of mode dvr: a preset or TF.json (default auto)");
  app.add_option("--steps", stepsText, "comma-separated steps in mm (default 0.25,0.5,1,2; --quick 0.5)");
  app.add_option("--widgets", widgetsFile, "2-D transfer function (a TF file with \"widgets\") for mode dvr2d");
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(out);

  auto volume = io::readVolume(in);
  if (!volume.ok()) {
    std::cerr << "bench_volume_render: " << volume.error().message << "\n";
    return 1;
  }
  auto ctx = vk::Context::create({});
  if (!ctx.ok()) {
    std::cerr << "bench_volume_render: " << ctx.error().message << "\n";
    return 1;
  }
  auto renderer = render::VolumeRenderer::create(**ctx).value();
  auto ops = render::TargetOps::create(**ctx).value();
  if (!renderer->setVolume(*volume).ok()) return 1;

  Vec3 lo, hi;
  volume->worldBounds(lo, hi);
  auto cameraAt = [&](double azimuthDeg) {
    geometry::OrbitParams p;
    p.centerMm = 0.5 * (lo + hi);
    p.fitRadiusMm = 0.5 * glm::length(hi - lo);
    p.azimuthDeg = std::remainder(azimuthDeg, 360.0);  // --frames may turn past the azimuth range
    p.fovDeg = 30.0;
    p.width = width;
    p.height = height;
    return geometry::makeOrbitCamera(p).value();
  };

  // The clinical defaults for a 3DRA: the automatic 3dra preset, shaded; MIP through the
  // volume's range; the iso-surface at the automatic wall threshold.
  auto loaded = render::loadTransferPreset(tfName, *volume);
  if (!loaded.ok()) {
    std::cerr << "bench_volume_render: --tf: " << loaded.error().message << "\n";
    return 1;
  }
  const render::TransferPreset preset = std::move(loaded).value();
  {
    std::ofstream tf(out + "/tf.json");
    tf << preset.transferFunction.toJson().dump(1);
  }
  const auto thresholds = seg::automaticThresholds(*volume);
  const ValueRange range = volume->valueRange();
  render::VolumeRenderSettings base;
  base.transferFunction = preset.transferFunction;
  base.gradientOpacity = preset.gradientOpacity;
  base.widgets = preset.widgets;
  base.windowLow = range.min;
  base.windowHigh = range.max;
  base.isoValue = thresholds.ok() ? thresholds->lower : 0.5 * (range.min + range.max);
  base.shading = true;

  std::vector<std::string> modes;
  for (const std::string& m : listItems(modesText))
    if (!m.empty()) modes.push_back(m);

  std::ofstream csv(out + "/time_error.csv");
  csv << "label,group,ms_per_frame,psnr_db,rmse\n";
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> steps = quick ? std::vector<double>{0.5} : std::vector<double>{0.25, 0.5, 1.0, 2.0};
  if (!stepsText.empty()) {
    steps.clear();
    for (const std::string& t : listItems(stepsText)) {
      char* end = nullptr;
      const double h = std::strtod(t.c_str(), &end);
      if (t.empty() || *end != '\0' || !(h >= 0.01 && h <= 20.0)) {
        std::cerr << "bench_volume_render: --steps: '" << t << "' is not a step in [0.01, 20] mm\n";
        return 1;
      }
      steps.push_back(h);
    }
  }

  std::vector<double> isoSearches;
  for (const std::string& t : listItems(isoSearchText)) {
    char* end = nullptr;
    const double r = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !(r > 0.0 && r <= 10.0)) {
      std::cerr << "bench_volume_render: --iso-search: '" << t << "' is not an interval in (0, 10] mm\n";
      return 1;
    }
    isoSearches.push_back(r);
  }

  for (const std::string& modeName : modes) {
    render::VolumeRenderSettings ref = base;
    const bool twoD = modeName == "dvr2d";
    if (twoD) {
      auto widgets = render::loadTransferPreset(widgetsFile.empty() ? "(--widgets not given)" : widgetsFile, *volume);
      if (!widgets.ok()) {
        std::cerr << "bench_volume_render: dvr2d: " << widgets.error().message << "\n";
        return 1;
      }
      ref.transferFunction = widgets->transferFunction;
      ref.gradientOpacity = widgets->gradientOpacity;
      ref.widgets = widgets->widgets;
    }
    auto mode = render::compositeModeFromName(twoD ? "dvr" : modeName);
    if (!mode.ok()) {
      std::cerr << "bench_volume_render: --modes: " << mode.error().message << "\n";
      return 1;
    }
    ref.mode = *mode;
    ref.stepMm = ref.mode == CompositeMode::Iso ? isoReferenceStep : referenceStep;
    ref.earlyTerminationTransmittance = 1e-6;
    const auto refStart = std::chrono::steady_clock::now();
    render::reference::ReferenceStats refStats;
    const Image reference =
        render::reference::referenceVolumeRender(*volume, *cameraAt(0.0), ref, width, height, {}, &refStats).value();
    const double refMs = millisecondsSince(refStart);
    (void)io::writePng(rgbOf(reference), out + "/reference_" + modeName + ".png", {0.0, 1.0}, 8);
    std::cerr << "reference " << modeName << ": " << refMs << " ms, " << refStats.samples << " samples\n";

    std::vector<Config> configs;
    auto add = [&](const std::string& group, const std::string& setting, render::VolumeRenderSettings s,
                   double zoomScale = 1.0) { configs.push_back({group, setting, s, zoomScale}); };
    for (double h : steps) {
      render::VolumeRenderSettings s = ref;
      s.stepMm = h;
      s.earlyTerminationTransmittance = 1.0 / 1024.0;
      if (twoD) {
        add("raycast post", "step " + fmt(h), s);
      } else if (ref.mode == CompositeMode::Dvr) {
        for (Classification c : {Classification::Post, Classification::Preintegrated, Classification::Pre}) {
          if (sweep && c == Classification::Pre) continue;
          s.classification = c;
          add(std::string("raycast ") + render::classificationName(c), "step " + fmt(h), s);
        }
        if (sweep) continue;
        s.classification = Classification::Post;
        s.method = render::RenderMethod::Slicing;
        if (h >= 0.5) add("slicing post", "step " + fmt(h), s);
        s.classification = Classification::Preintegrated;
        if (h >= 0.5) add("slicing preintegrated", "step " + fmt(h), s);
      } else {
        add(std::string("raycast ") + modeName, "step " + fmt(h), s);
        if (ref.mode == CompositeMode::Iso)
          for (double r : isoSearches) {
            s.isoRefineStepMm = r;
            add("raycast iso search " + fmt(r), "step " + fmt(h), s);
          }
      }
    }
    if (!quick && !sweep && twoD) {
      render::VolumeRenderSettings s = ref;
      s.stepMm = 0.5;
      s.earlyTerminationTransmittance = 1.0 / 1024.0;
      s.emptySpaceSkipping = false;
      add("no skipping", "step 0.5", s);
    }
    if (!quick && !sweep && !twoD) {
      render::VolumeRenderSettings s = ref;
      s.stepMm = 0.5;
      s.earlyTerminationTransmittance = 1.0 / 1024.0;
      if (ref.mode == CompositeMode::Dvr) s.classification = Classification::Preintegrated;
      for (Interpolation i : {Interpolation::Nearest, Interpolation::Cubic}) {
        s.interpolation = i;
        add("interpolation", std::string(render::interpolationName(i)) + " step 0.5", s);
      }
      s.interpolation = Interpolation::Linear;
      if (ref.mode == CompositeMode::Mip) {
        s.adaptiveResultBound = true;  // what vr and the viewer use: the bound paused where it does not pay
        add("adaptive bound", "step 0.5", s);
        s.adaptiveResultBound = false;
      }
      s.emptySpaceSkipping = false;
      add("no skipping", "step 0.5", s);
      if (ref.mode == CompositeMode::Dvr) {
        s.emptySpaceSkipping = true;
        s.earlyTerminationTransmittance = 0.0;
        add("no early termination", "step 0.5", s);
      }
    }
    if (!twoD && !sweep) {
      // Zoom rendering (render/volume/target_ops.h): the interactive frame at a reduced
      // resolution, enlarged bicubically on the GPU, scored at full size like every other row.
      render::VolumeRenderSettings s = ref;
      s.stepMm = ref.mode == CompositeMode::Dvr ? 1.0 : 0.5;
      s.earlyTerminationTransmittance = 1.0 / 1024.0;
      if (ref.mode == CompositeMode::Dvr) s.classification = Classification::Preintegrated;
      for (double scale : {0.5, 0.7})
        add("zoom", (ref.mode == CompositeMode::Dvr ? "preintegrated step 1 x" : "step 0.5 x") + fmt(scale), s, scale);
    }

    for (const Config& c : configs) {
      std::vector<double> ms;
      Image first;
      render::VolumeRenderStats stats;
      auto target = render::RenderTarget::create(**ctx, width, height).value();
      const bool zoom = c.zoomScale < 1.0;
      auto reduced = render::RenderTarget::create(**ctx, std::max(8, int(std::lround(width * c.zoomScale))),
                                                  std::max(8, int(std::lround(height * c.zoomScale))))
                         .value();
      render::RenderTarget& drawn = zoom ? reduced : target;
      // One untimed frame first: pipeline creation and the classification rebuild.
      (void)renderer->render(*cameraAt(-1.0), c.settings, drawn, false);
      for (int f = 0; f < frames; ++f) {
        const auto camera = cameraAt(double(f));
        const auto started = std::chrono::steady_clock::now();
        auto frame = renderer->render(*camera, c.settings, drawn, f == 0 && !zoom);
        if (!frame.ok()) {
          std::cerr << "bench_volume_render: " << c.group << " " << c.label << ": " << frame.error().message << "\n";
          return 1;
        }
        if (zoom) {
          auto enlarged = ops->upscale(reduced, target, f == 0);
          if (!enlarged.ok()) {
            std::cerr << "bench_volume_render: zoom: " << enlarged.error().message << "\n";
            return 1;
          }
          if (f == 0) frame->rgba = std::move(enlarged).value();
        }
        ms.push_back(millisecondsSince(started));
        if (f == 0) {
          first = std::move(frame->rgba);
          stats = frame->stats;
        }
      }
      const Score e = score(first, reference);
      const double p50 = percentile(ms, 0.5);
      std::string file = modeName + "_" + c.group + "_" + c.label + ".png";
      std::replace(file.begin(), file.end(), ' ', '_');
      (void)io::writePng(rgbOf(first), out + "/" + file, {0.0, 1.0}, 8);
      csv << c.label << "," << modeName << " " << c.group << "," << p50 << "," << e.psnrDb << "," << e.rmse << "\n";
      csv.flush();
      rows.push_back({{"volume", label},
                      {"mode", modeName},
                      {"group", c.group},
                      {"setting", c.label},
                      {"p50_ms", p50},
                      {"p95_ms", percentile(ms, 0.95)},
                      {"fps", 1000.0 / p50},
                      {"psnr_db", e.psnrDb},
                      {"rmse", e.rmse},
                      {"samples_taken", stats.samplesTaken},
                      {"samples_skipped", stats.samplesSkipped},
                      {"slices_drawn", stats.slicesDrawn},
                      {"image", file}});
      std::cerr << modeName << " " << c.group << " " << c.label << ": " << p50 << " ms, " << e.psnrDb << " dB\n";
    }
    rows.push_back({{"volume", label}, {"mode", modeName}, {"group", "reference"}, {"step_mm", ref.stepMm},
                    {"cpu_ms", refMs}, {"samples", refStats.samples}});
  }
  nlohmann::json result = {{"volume", label},
                           {"input", in},
                           {"width", width},
                           {"height", height},
                           {"frames", frames},
                           {"device", (*ctx)->deviceName()},
                           {"reference_step_mm", referenceStep},
                           {"iso_reference_step_mm", isoReferenceStep},
                           {"iso_value", base.isoValue},
                           {"window", {base.windowLow, base.windowHigh}},
                           {"rows", rows}};
  std::ofstream(out + "/results.json") << result.dump(1);
  std::cout << result.dump() << "\n";
  return 0;
}

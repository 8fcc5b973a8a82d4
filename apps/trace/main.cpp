// angiofuse-trace: replays a scripted fusion session headless and reports frame times per
// pass and category (still, fluoroscopy-only, moving), and the moving frames' error against
// the full-resolution frame. Writes trace.json, trace.csv and two plots to --out; the summary
// (keys in DESIGN.md) is the last output on stdout.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/timing.h"
#include "apps/cli/cli_values.h"
#include "apps/session/live_option_ranges.h"
#include "apps/session/phantom_session.h"
#include "apps/trace/live_run.h"
#include "apps/trace/soak.h"
#include "apps/session/frame_helpers.h"
#include "apps/trace/trace_report.h"
#include "core/image_resample.h"
#include "core/log.h"
#include "io/image_io.h"
#include "scene/scene.h"
#include "vk/context.h"
#include "vk/vk_check.h"

using namespace af;
using app::geometryFor;
using app::renderReduced;
using app::residentMiB;

namespace {

struct TraceArgs {
  std::string out = "trace-out";
  std::string size = "small";
  int width = 512, height = 512;
  int framesPerPhase = 60;
  double fps = 15.0;
  int movingFactor = 2;  // reduced resolution divisor while moving
  double movingSamplesPerVoxel = 1.0;  // slab slices per voxel while moving
  double soakMinutes = 0.0;            // > 0: run the soak script (soak.h) instead of the trace
  bool soakPaced = false;              // the soak's frames start at their session time
  app::FaultInjectionOptions fault;    // injected into the live run (testing)
  bool live = false;                   // the live run (live_run.h) instead of the trace
  double motionCheckPeriodS = 2.0;     // the live run's patient-motion check (0: off)
  int faultFrame = 30, recoveryFaults = 0;
  bool faultGiven = false;
  bool validation = false;             // the live run's devices with the Khronos validation layer
  std::string liveOnly = "auto";       // the live run's live-only path while the device works
};

// The frame as the fused view shows it: marked when the registration is not confirmed.
Image shownFrame(const Image& rgb, bool registrationUnconfirmed) {
  Image out = rgb;
  if (registrationUnconfirmed) app::markUnconfirmedRegistration(out);
  return out;
}

void fill(trace::FrameRecord& r, const render::FusionFrame& f) {
  const render::FusionTimings& t = f.timings;
  r.gpuMs = t.gpuTotalMs;
  r.meshMs = t.meshMs;
  r.slabMs = t.slabMs;
  r.blendMs = t.blendMs;
  r.copyMs = t.copyMs;
  r.slices = t.slicesDrawn;
}

int runLive(const TraceArgs& a, app::PhantomSession& s, const std::vector<Image>& fluoroFrames) {
  app::LiveSession::keepFrameMemoryMapped();
  trace::LiveRunOptions o;
  o.out = a.out;
  o.width = a.width;
  o.height = a.height;
  o.fps = a.fps;
  o.movingFactor = a.movingFactor;
  o.movingSamplesPerVoxel = a.movingSamplesPerVoxel;
  o.firstFaultFrame = a.faultFrame;
  o.framesPerFault = a.framesPerPhase;
  o.vulkanCallsAfter = a.fault.after > 0 ? a.fault.after : 1;
  o.recoveryFaults = a.recoveryFaults;
  o.validation = a.validation;
  o.motionCheckPeriodS = a.motionCheckPeriodS;
  o.liveOnly = a.liveOnly == "gpu" ? app::LiveOnlyPath::Gpu : a.liveOnly == "cpu" ? app::LiveOnlyPath::Cpu : app::LiveOnlyPath::Auto;
  if (a.faultGiven) {
    for (const std::string& name : a.fault.kinds) {
      auto f = app::injectedFaultNamed(name);
      if (!f.ok()) throw std::runtime_error(f.error().message);
      o.faults.push_back(f.value());
      o.faultNames.push_back(name);
    }
  }
  return trace::runLive(o, s, fluoroFrames, scene::Scene::defaultBlend());
}

int run(const TraceArgs& a) {
  std::filesystem::create_directories(a.out);
  auto ctx = vk::Context::create({});
  if (!ctx.ok()) throw std::runtime_error(ctx.error().message);
  app::PhantomSessionOptions so;
  so.gridSize = a.size == "seed" ? 256 : 128;
  so.detectorWidthPx = a.width;
  so.detectorHeightPx = a.height;
  so.fluoroFrames = std::min(a.framesPerPhase, 16);  // frames cycle; their simulation is not timed
  so.framesPerSecond = a.fps;
  auto session = app::buildPhantomSession(**ctx, so);
  if (!session.ok()) throw std::runtime_error(session.error().message);
  app::PhantomSession& s = **session;
  const geometry::CarmPose pose = s.pose;

  auto frames = app::simulateFluoroFrames(s, so.fluoroFrames);
  if (!frames.ok()) throw std::runtime_error(frames.error().message);
  const std::vector<Image> fluoroFrames = std::move(frames).value();
  if (a.live) return runLive(a, s, fluoroFrames);

  auto makeRenderer = [&](int factor) {
    // Preview quality while moving: the reduced frame also takes fewer slices per voxel.
    auto r = app::makeSessionRenderer(**ctx, s, a.width, a.height, factor, a.movingSamplesPerVoxel);
    if (!r.ok()) throw std::runtime_error(r.error().message);
    return std::move(r).value();
  };
  auto full = makeRenderer(1);
  auto reduced = makeRenderer(a.movingFactor);
  const FluoroBlendSettings blend = scene::Scene::defaultBlend();
  const geometry::CarmGeometry still = geometryFor(pose, 1);

  std::vector<trace::FrameRecord> records;
  int frameIndex = 0;
  auto unwrapFrame = [](Result<render::FusionFrame> r) {
    if (!r.ok()) throw std::runtime_error(r.error().message);
    return std::move(r).value();
  };
  // Warm-up (pipeline JIT, first allocations) is not recorded.
  unwrapFrame(full->render(still, &fluoroFrames[0], blend, true));
  unwrapFrame(renderReduced(*reduced, pose, a.movingFactor, fluoroFrames[0], blend, a.width, a.height));

  if (a.soakMinutes > 0.0) {
    trace::SoakOptions so;
    so.minutes = a.soakMinutes;
    so.fps = a.fps;
    so.width = a.width;
    so.height = a.height;
    so.movingFactor = a.movingFactor;
    so.paced = a.soakPaced;
    so.out = a.out;
    return trace::runSoak(so, s, fluoroFrames, {full.get(), reduced.get()}, blend);
  }

  const double rssAfterWarmUp = residentMiB();
  logInfo("trace: still frames (full resolution, full quality)");
  for (int i = 0; i < a.framesPerPhase; ++i, ++frameIndex) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto f = unwrapFrame(full->render(still, &fluoroFrames[size_t(frameIndex) % fluoroFrames.size()], blend, true));
    trace::FrameRecord r{frameIndex, "still", "still", millisecondsSince(t0)};
    fill(r, f);
    records.push_back(r);
  }
  logInfo("trace: fluoroscopy-only frames");
  for (int i = 0; i < a.framesPerPhase; ++i, ++frameIndex) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto f = unwrapFrame(full->render(still, &fluoroFrames[size_t(frameIndex) % fluoroFrames.size()], blend, false));
    trace::FrameRecord r{frameIndex, "fluoro_only", "fluoro_only", millisecondsSince(t0)};
    fill(r, f);
    records.push_back(r);
  }
  logInfo("trace: C-arm moving, then slab moving (reduced resolution)");
  for (int phase = 0; phase < 2; ++phase) {
    geometry::CarmPose moving = pose;
    render::Slab slab = s.slab;
    for (int i = 0; i < a.framesPerPhase; ++i, ++frameIndex) {
      if (phase == 0) moving.primaryDeg = pose.primaryDeg + 0.5 * i;
      else {
        slab.centerMm = s.slab.centerMm + slab.normal * (0.5 * i - 10.0);
        for (auto* r : {full.get(), reduced.get()})
          if (auto st = r->updateSoftTissue(slab, s.transferFunction); !st.ok()) throw std::runtime_error(st.error().message);
      }
      const Image& fluoro = fluoroFrames[size_t(frameIndex) % fluoroFrames.size()];
      const auto t0 = std::chrono::steady_clock::now();
      const auto f = unwrapFrame(renderReduced(*reduced, moving, a.movingFactor, fluoro, blend, a.width, a.height));
      trace::FrameRecord r{frameIndex, phase == 0 ? "carm_moving" : "slab_moving", "moving", millisecondsSince(t0)};
      fill(r, f);
      if (i % 10 == 0) {  // the reference full frame, not part of the timing
        const auto ref = unwrapFrame(full->render(geometryFor(moving, 1), &fluoro, blend, true, true));
        const ImageDifference d = compareImages(f.rgb, ref.rgb);
        r.errorMeanAbs = d.meanAbs;
        r.errorPsnrDb = d.psnrDb;
      }
      records.push_back(r);
    }
  }
  const double rssAfterSession = residentMiB();  // before the quality sweep adds renderers
  for (auto* r : {full.get(), reduced.get()}) (void)r->updateSoftTissue(s.slab, s.transferFunction);

  // Time against error for the resolution knob at the still pose.
  std::vector<trace::QualityPoint> quality;
  const auto reference = unwrapFrame(full->render(still, &fluoroFrames[0], blend, true, true));
  for (int factor : {1, 2, 4}) {
    auto renderer = factor == 1 ? nullptr : makeRenderer(factor);
    std::vector<double> times;
    render::FusionFrame frame;
    for (int k = 0; k < 5; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      frame = factor == 1 ? unwrapFrame(full->render(still, &fluoroFrames[0], blend, true, true))
                          : unwrapFrame(renderReduced(*renderer, pose, factor, fluoroFrames[0], blend, a.width, a.height));
      times.push_back(millisecondsSince(t0));
    }
    quality.push_back({"1/" + std::to_string(factor) + (factor == 1 ? "" : " preview"), trace::percentiles(times).p50,
                       compareImages(frame.rgb, reference.rgb).meanAbs});
  }

  // Time against error for the slab's sampling density (slices per voxel), point-sampled and
  // pre-integrated, full resolution, against 8 point samples per voxel.
  std::vector<trace::QualityPoint> slabQuality;
  {
    std::vector<std::pair<double, render::FusionFrame>> frames;
    const std::pair<double, bool> settings[] = {{8.0, false}, {4.0, false}, {2.0, false}, {1.0, false}, {0.5, false},
                                                {2.0, true}, {1.0, true}, {0.5, true}};
    for (auto [spv, preintegrated] : settings) {
      auto r = render::FusionRenderer::create(**ctx, a.width, a.height);
      if (!r.ok()) throw std::runtime_error(r.error().message);
      if (auto st = (*r)->setMesh(&s.vessels.mesh); !st.ok()) throw std::runtime_error(st.error().message);
      render::SoftTissueLayer layer = s.softTissueLayer();
      layer.samplesPerVoxel = spv;
      layer.preintegrated = preintegrated;
      if (auto st = (*r)->setSoftTissue(&layer); !st.ok()) throw std::runtime_error(st.error().message);
      std::vector<double> times;
      render::FusionFrame frame;
      for (int k = 0; k < 3; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        frame = unwrapFrame((*r)->render(still, &fluoroFrames[0], blend, true, true));
        times.push_back(millisecondsSince(t0));
      }
      frames.push_back({spv, frame});
      slabQuality.push_back({std::to_string(spv).substr(0, 3) + (preintegrated ? " spv pre-int" : " spv"),
                             trace::percentiles(times).p50,
                             compareImages(frame.rgb, frames.front().second.rgb).meanAbs});
    }
  }

  nlohmann::json summary = trace::summaryJson(records);
  summary["rss_mib"] = {{"after_warm_up", rssAfterWarmUp}, {"after_session", rssAfterSession},
                        {"growth_fraction", rssAfterWarmUp > 0 ? (rssAfterSession - rssAfterWarmUp) / rssAfterWarmUp : 0.0}};
  summary["width"] = a.width;
  summary["height"] = a.height;
  summary["device"] = (*ctx)->deviceName();
  summary["size"] = a.size;
  summary["fps_target"] = a.fps;
  summary["moving_resolution_divisor"] = a.movingFactor;
  summary["moving_samples_per_voxel"] = a.movingSamplesPerVoxel;
  summary["mesh_triangles"] = s.vessels.mesh.triangleCount();
  summary["preview_mesh_triangles"] = s.previewMesh.triangleCount();
  summary["session_setup_ms"] = s.timingsMs;
  if (!s.registration.is_null()) summary["registration"] = s.registration;
  nlohmann::json q = nlohmann::json::array();
  for (const auto& p : quality) q.push_back({{"resolution", p.label}, {"p50_ms", p.ms}, {"mean_abs_error", p.meanAbsError}});
  summary["time_against_error"] = q;
  nlohmann::json sq = nlohmann::json::array();
  for (const auto& p : slabQuality) sq.push_back({{"samples_per_voxel", p.label}, {"p50_ms", p.ms}, {"mean_abs_error_vs_8spv", p.meanAbsError}});
  summary["slab_sampling_time_against_error"] = sq;
  const std::string dir = a.out + "/";
  nlohmann::json doc = summary;
  doc["per_frame"] = nlohmann::json::array();
  for (const auto& r : records)
    doc["per_frame"].push_back({{"index", r.index}, {"phase", r.phase}, {"cpu_ms", r.cpuMs}, {"gpu_ms", r.gpuMs},
                                {"mesh_ms", r.meshMs}, {"slab_ms", r.slabMs}, {"blend_ms", r.blendMs}});
  for (const Status& st : {trace::writeCsv(records, dir + "trace.csv"), trace::plotFrameTimes(records, dir + "frame_times.png"),
                           trace::plotTimeAgainstError(quality, dir + "time_against_error.png"),
                           trace::plotTimeAgainstError(slabQuality, dir + "slab_sampling_time_against_error.png"),
                           io::writePng(shownFrame(reference.rgb, s.registrationUnconfirmed), dir + "reference_frame.png", {0, 1})})
    if (!st.ok()) throw std::runtime_error(st.error().message);
  if (auto st = trace::writeJsonAtomic(doc, dir + "trace.json"); !st.ok()) throw std::runtime_error(st.error().message);
  std::printf("%s\n", summary.dump(2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"angiofuse-trace: offline performance trace of the fused view"};
  TraceArgs a;
  app.add_option("--out", a.out, "output folder");
  app.add_option("--size", a.size, "phantom size: small (128) or seed (256)")->check(CLI::IsMember({"small", "seed"}));
  app.add_option("--width", a.width, "detector width in pixels")->check(af::app::inRange(af::app::kLiveViewPxRange));
  app.add_option("--height", a.height, "detector height in pixels")->check(af::app::inRange(af::app::kLiveViewPxRange));
  app.add_option("--frames", a.framesPerPhase, "frames per phase")->check(af::app::inRange(af::app::kTraceFramesPerPhaseRange));
  app.add_option("--fps", a.fps, "fluoroscopy frame rate")->check(CLI::IsMember({7.5, 15.0, 30.0}));
  app.add_option("--moving-divisor", a.movingFactor, "resolution divisor while moving")->check(CLI::IsMember({1, 2, 4}));
  app.add_option("--moving-samples-per-voxel", a.movingSamplesPerVoxel, "slab slices per voxel while moving")
      ->check(af::app::inRange(af::render::kSlabSamplesPerVoxelRange));
  app.add_option("--soak-minutes", a.soakMinutes,
                 "run the soak script for this much session time instead of the trace (exit 3: a criterion failed)")
      ->check(af::app::inRange(af::app::kSoakMinutesRange));
  app.add_flag("--soak-paced", a.soakPaced,
               "start each soak frame at its session time, as the fluoroscopy feed does (30 minutes take 30 "
               "minutes); default: back to back")
      ->needs("--soak-minutes");
  app.add_flag("--live", a.live,
                             "run the live session (paced at --fps, the fused view with live-only fallbacks and "
                             "recovery; live.json) instead of the trace; --frames is the frames per injected fault");
  app.add_option("--motion-check-period", a.motionCheckPeriodS,
                 "live run: seconds between patient-motion checks of the frame on screen (0: none; default 2)")
      ->check(af::app::inRange(af::app::kMotionCheckPeriodSRange));
  a.fault.addTo(app, "of the live frame thread at each fault (default 1)", true);
  app.add_option("--inject-fault-frame", a.faultFrame, "testing: live frames before the first injected fault")
      ->check(af::app::inRange({1, 1000000, ""}));
  app.add_flag("--validation", a.validation, "live run: every device with the Khronos validation layer");
  app.add_option("--live-only-path", a.liveOnly,
                 "live run: what draws the live-only view while the device works: gpu (its fluoroscopy-only "
                 "renderer), cpu, auto (cpu on a CPU device; default)")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}));
  app.add_option("--recovery-faults", a.recoveryFaults,
                 "testing: rebuild attempts after each injected fault that fail as well (the back-off)")
      ->check(af::app::inRange({0, 10, ""}));
  af::app::refuseEmptyAndNonFiniteValues(app);
  try {
    app.parse(argc, argv);
    // --inject-fault-after alone injects the default kind (device_lost), as it always did.
    a.faultGiven = app.count("--inject-fault") > 0 || app.count("--inject-fault-after") > 0;
    a.live = a.live || a.faultGiven;
    if (a.live && a.soakMinutes > 0.0) throw CLI::ValidationError("--live / --inject-fault", "exclude --soak-minutes");
    for (const char* liveOnly : {"--validation", "--live-only-path", "--recovery-faults", "--inject-fault-frame",
                                 "--motion-check-period"})
      if (!a.live && app.count(liveOnly) > 0)
        throw CLI::ValidationError(liveOnly, "applies to the live run only (--live or --inject-fault)");
    return run(a);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "angiofuse-trace: error: %s\n", e.what());
    return 1;
  }
}

#include "apps/trace/live_run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <stdexcept>
#include <thread>

#include "apps/session/live_report.h"
#include "apps/session/motion_schedule.h"
#include "apps/trace/trace_report.h"
#include "core/image_resample.h"
#include "core/log.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/nifti_writer.h"

namespace af::trace {

namespace {

using Clock = app::LiveClock;
using app::controlStream;
using app::GapStats;
using app::LiveFaultEvent;
using app::LiveRecord;
using app::liveReportJson;
using app::writeLiveCsv;

double msBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

void orThrow(const Status& s) {
  if (!s.ok()) throw std::runtime_error(s.error().message);
}
template <typename T>
T orThrow(Result<T> r) {
  if (!r.ok()) throw std::runtime_error(r.error().message);
  return std::move(r).value();
}

// The session's layers as files, and the source that reads them back.
std::unique_ptr<app::LayerSource> writeLayers(const app::PhantomSession& s, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const app::FileLayerSource::Paths paths{dir + "/vessels.ply", dir + "/vessels_preview.ply", dir + "/ct.nii"};
  orThrow(io::writeMesh(s.vessels.mesh, paths.mesh));
  orThrow(io::writeMesh(s.previewMesh, paths.previewMesh));
  orThrow(io::writeNifti(s.ct.volume, paths.volume));
  return std::make_unique<app::FileLayerSource>(paths, *s.liveLayers(false));
}

}  // namespace

int runLive(const LiveRunOptions& o, app::PhantomSession& s, const std::vector<Image>& fluoroFrames,
            const FluoroBlendSettings& blend) {
  app::LiveFaultInjector injector;
  injector.vulkanCallsAfter = o.vulkanCallsAfter;
  injector.recoveryFaults = o.recoveryFaults;
  app::LiveSessionOptions lo;
  lo.width = o.width;
  lo.height = o.height;
  lo.movingFactor = o.movingFactor;
  lo.movingSamplesPerVoxel = o.movingSamplesPerVoxel;
  lo.blend = blend;
  lo.registrationUnconfirmed = s.registrationUnconfirmed;
  lo.context.validation = o.validation;
  lo.liveOnly = o.liveOnly;
  lo.rebuildHook = injector.hook();
  app::LiveInput in{s.pose, s.slab, &fluoroFrames[0], false};
  app::LiveSession session(lo, writeLayers(s, o.out + "/layers"), in);
  if (!session.waitUntilFull(in, 120000.0)) throw std::runtime_error("live run: the fused view did not come up at start");
  auto pre = session.renderCheckFrame(in);
  if (!pre.ok()) throw std::runtime_error("live run: check frame before the stream: " + pre.error().message);
  app::CpuFluoroPath cpuReference;
  const Image liveOnly = cpuReference.render(fluoroFrames[0], blend);

  // The motion check's own device: a fault of the session's never reaches it, nor one of its the session.
  std::unique_ptr<vk::Context> checkContext;
  std::unique_ptr<app::MotionSchedule> motionCheck;
  if (o.motionCheckPeriodS > 0.0) {
    vk::ContextOptions co;
    co.validation = o.validation;
    checkContext = orThrow(vk::Context::create(co));
    motionCheck = orThrow(app::MotionSchedule::forSession(*checkContext, s, o.motionCheckPeriodS));
  }
  std::string motionCheckError;
  const double periodMs = 1000.0 / o.fps;
  constexpr double kFrameMarginMs = 4.0;  // left free before each next frame is due

  const int total = o.firstFaultFrame + int(std::max<size_t>(1, o.faults.size())) * o.framesPerFault;
  logInfo("live run: " + std::to_string(total) + " frames at " + std::to_string(o.fps) + " fps, " +
          std::to_string(o.faults.size()) + " faults");
  std::vector<LiveRecord> records;
  std::vector<LiveFaultEvent> events;
  std::vector<int> savedDegraded(o.faults.size(), 0), savedRecovered(o.faults.size(), 0);
  const auto start = Clock::now();
  size_t nextFault = 0;
  // The stream runs its scheduled frames, and on until the fused view is back if the last fault
  // has not recovered by then (at most 20 s more): a slow recovery is measured, not cut off.
  const int maxFrames = total + int(20.0 * o.fps);
  for (int n = 0; n < maxFrames && (n < total || nextFault < o.faults.size() ||
                                    session.status().state != app::LiveState::Full); ++n) {
    const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(n / o.fps));
    std::this_thread::sleep_until(due);
    in.fluoro = &fluoroFrames[size_t(n) % fluoroFrames.size()];
    // A fault is injected at its frame, or later when the previous one has not recovered yet.
    if (nextFault < o.faults.size() && n >= o.firstFaultFrame + int(nextFault) * o.framesPerFault &&
        session.status().state == app::LiveState::Full) {
      events.push_back({o.faultNames[nextFault], n, msBetween(start, Clock::now()), session.failures().size()});
      injector.inject(o.faults[nextFault], session, in);
      ++nextFault;
    }
    const auto t0 = Clock::now();
    app::LiveFrame f = session.deliver(in);
    const auto t1 = Clock::now();
    records.push_back({n, msBetween(start, due), msBetween(start, t1), msBetween(t0, t1), f.status.state, f.status.path,
                       f.status.failure, f.status.attempt, f.status.text});
    if (motionCheck && motionCheckError.empty()) {
      // The check of the frame on screen, in the time left before the next one is due.
      const double budgetMs = msBetween(Clock::now(), due) + periodMs - kFrameMarginMs;
      auto work = std::async(std::launch::async, [&]() -> Status {
        AF_TRY(motionCheck->offer(*in.fluoro, in.pose, n / o.fps));
        const Result<double> spentMs = motionCheck->runIdle(budgetMs);
        return spentMs.ok() ? Status{} : Status(spentMs.error());
      });
      const Status checked = work.get();
      if (!checked.ok()) motionCheckError = checked.error().message;  // the stream goes on without it
    }
    if (!events.empty()) {
      const size_t k = events.size() - 1;
      const bool fused = f.status.path == app::LivePath::Fused;
      const std::string stem = o.out + "/live_" + std::to_string(k) + "_" + events[k].kind;
      if (!fused && !savedDegraded[k]++) orThrow(io::writePng(f.rgb, stem + "_degraded.png", {0, 1}));
      if (fused && savedDegraded[k] && !savedRecovered[k]++) orThrow(io::writePng(f.rgb, stem + "_recovered.png", {0, 1}));
    }
  }
  nlohmann::json summary = liveReportJson(records, events, session.failures(), start, o.fps);
  summary["faults_requested"] = o.faultNames;
  if (motionCheck) {
    const app::MotionVerdict& v = motionCheck->verdict();
    const app::Percentiles busy = app::percentiles(motionCheck->checkBusyMs());
    summary["motion_check"] = {{"period_s", o.motionCheckPeriodS}, {"started", motionCheck->checksStarted()},
                               {"finished", motionCheck->checksFinished()}, {"last_verdict", v.known ? v.text : "none yet"},
                               {"last_moved", v.moved}, {"last_similarity", v.similarity},
                               {"last_displacement_mm", v.displacementMm}, {"busy_ms_p50", busy.p50},
                               {"busy_ms_max", busy.max}, {"step_estimate_ms", motionCheck->stepEstimateMs()},
                               {"latency_s_max", app::percentiles(motionCheck->checkLatencyS()).max},
                               {"error", motionCheckError}};
  }
  summary["faults_injected"] = events.size();

  // The layers back: the check frame again, against the one before the stream.
  const bool fullAtEnd = session.waitUntilFull(in, 30000.0);
  in.fluoro = &fluoroFrames[0];
  auto post = fullAtEnd ? session.renderCheckFrame(in) : Result<Image>(makeError(ErrorCode::InvalidArgument, "not recovered"));
  bool layersBack = false;
  if (post.ok()) {
    const ImageDifference same = compareImages(post.value(), pre.value()), layers = compareImages(pre.value(), liveOnly);
    layersBack = same.maxAbs <= 2.0 / 255.0;
    summary["check_frame"] = {{"after_vs_before_mean_abs", same.meanAbs}, {"after_vs_before_max_abs", same.maxAbs},
                              {"fused_vs_live_only_mean_abs", layers.meanAbs}, {"tolerance_max_abs", 2.0 / 255.0}};
    orThrow(io::writePng(post.value(), o.out + "/live_check_after.png", {0, 1}));
  } else {
    summary["check_frame"] = {{"error", post.error().message}};
  }
  orThrow(io::writePng(pre.value(), o.out + "/live_check_before.png", {0, 1}));
  summary["layers_back"] = layersBack;
  summary["rebuilds_started"] = session.rebuildsStarted();
  summary["device"] = session.deviceName();
  summary["width"] = o.width;
  summary["height"] = o.height;

  const GapStats control = controlStream(int(records.size()), o.fps, fluoroFrames, blend);
  summary["control"] = app::gapStatsJson(control, records.size());
  // Every frame the feed brought was delivered (one record per frame, in order).
  bool delivered = int(records.size()) >= total;
  for (size_t i = 0; i < records.size(); ++i) delivered = delivered && records[i].index == int(i);
  // The gaps: within two frame periods, or (this shared VM stalls any process for tens of ms,
  // docs/RELIABILITY.md) no more gaps over two periods than the no-Vulkan control stream plus one.
  const int over = summary["gaps_over_limit"].get<int>();
  const bool gapsStrict = summary["max_gap_ms"].get<double>() <= summary["gap_limit_ms"].get<double>();
  const bool gapsOk = app::gapsWithinControl(over, control);
  const bool ok = delivered && summary["all_recovered"].get<bool>() && events.size() == o.faults.size() && layersBack && gapsOk;
  summary["every_frame_delivered"] = delivered;
  summary["max_gap_within_limit"] = gapsStrict;
  summary["gaps_within_control_plus_1"] = gapsOk;
  summary["gap_criterion_met"] = gapsOk;
  summary["criteria_met"] = ok;
  orThrow(writeLiveCsv(records, o.out + "/live.csv"));
  orThrow(writeJsonAtomic(summary, o.out + "/live.json"));
  std::printf("%s\n", summary.dump(2).c_str());
  return ok ? 0 : 3;
}

}  // namespace af::trace

#include "apps/trace/soak.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "apps/session/frame_helpers.h"
#include "apps/trace/soak_control.h"
#include "apps/trace/trace_report.h"
#include "core/log.h"
#include "core/steal_time.h"
#include "core/timing.h"

namespace af::trace {

using app::geometryFor;
using app::renderReduced;
using app::residentMiB;

namespace {

// The frame-time criterion's allowance over the control's share (issue 17: one point).
constexpr double kAllowedExcessOverControl = 0.01;

enum class Step { CarmMoving, SlabMoving, Still, FluoroOnly };

// What the script does at frame n (session time n / fps), and the motion parameter in [0, 1).
Step stepAt(int n, double fps, double& phase) {
  const double t = std::fmod(double(n) / fps, 20.0);
  const int frameInCycle = int(std::lround(t * fps));
  phase = 0.0;
  if (t < 2.0) return phase = t / 2.0, Step::CarmMoving;
  if (frameInCycle == int(std::lround(2.0 * fps))) return Step::Still;
  if (t >= 10.0 && t < 11.0) return phase = t - 10.0, Step::SlabMoving;
  if (frameInCycle == int(std::lround(11.0 * fps))) return Step::Still;
  return Step::FluoroOnly;
}

double triangle(double phase) { return phase < 0.5 ? 4.0 * phase - 1.0 : 3.0 - 4.0 * phase; }  // -1 .. 1 .. -1

// Frame-time statistics of one category, judged on the wall clock, with the same frames' CPU
// time beside them.
nlohmann::json judge(const std::vector<const FrameRecord*>& frames, long& slowFrames) {
  std::vector<double> wall, cpu;
  for (const FrameRecord* f : frames) wall.push_back(f->cpuMs), cpu.push_back(f->processCpuMs);
  const Percentiles pw = percentiles(wall), pc = percentiles(cpu);
  long slow = 0, slowCpu = 0, slowWallOnly = 0;
  for (const FrameRecord* f : frames) {
    const bool overWall = f->cpuMs > 3.0 * pw.p50, overCpu = f->processCpuMs > 3.0 * pc.p50;
    slow += overWall, slowCpu += overCpu, slowWallOnly += overWall && !overCpu;
  }
  slowFrames = slow;
  return {{"frames", pw.count}, {"p50_ms", pw.p50}, {"p99_ms", pw.p99}, {"max_ms", pw.max},
          {"max_over_median", pw.max / pw.p50}, {"frames_over_3x_median", slow},
          {"process_cpu", {{"p50_ms", pc.p50}, {"p99_ms", pc.p99}, {"max_ms", pc.max},
                           {"frames_over_3x_median", slowCpu}}},
          {"frames_over_3x_median_in_wall_time_only", slowWallOnly}};
}

Result<render::FusionFrame> unwrapOrThrow(Result<render::FusionFrame> f) {
  if (!f.ok()) throw std::runtime_error(f.error().message);
  return f;
}

}  // namespace

int runSoak(const SoakOptions& o, app::PhantomSession& s, const std::vector<Image>& fluoroFrames,
            const SoakRenderers& r, const FluoroBlendSettings& blend) {
  const int total = int(std::lround(o.minutes * 60.0 * o.fps));
  const int warmUp = int(std::lround(20.0 * o.fps));  // one script cycle
  if (total <= warmUp) throw std::runtime_error("the soak needs more than one 20 s cycle (--soak-minutes)");
  const geometry::CarmPose start = s.pose;
  const geometry::CarmGeometry still = geometryFor(start, 1);
  std::vector<FrameRecord> records;
  records.reserve(size_t(total));
  std::vector<std::pair<int, double>> rss;  // (frame, MiB) once per cycle
  logInfo("soak: " + std::to_string(total) + " frames (" + std::to_string(o.minutes) + " min at " +
          std::to_string(o.fps) + " fps)");
  const double stealStart = machineStealSeconds();
  const auto soakStart = std::chrono::steady_clock::now();
  long lateStarts = 0;  // paced frames whose session time had passed when the previous one ended
  bool layersChanged = true;  // the still frame after a motion re-renders the layers
  for (int n = 0; n < total; ++n) {
    double phase = 0.0;
    const Step step = stepAt(n, o.fps, phase);
    const Image& fluoro = fluoroFrames[size_t(n) % fluoroFrames.size()];
    if (step == Step::SlabMoving || (step == Step::Still && layersChanged)) {
      render::Slab slab = s.slab;
      if (step == Step::SlabMoving) slab.centerMm += slab.normal * (8.0 * triangle(phase));
      for (render::FusionRenderer* renderer : {r.full, r.reduced})
        if (auto st = renderer->updateSoftTissue(slab, s.transferFunction); !st.ok()) throw std::runtime_error(st.error().message);
    }
    if (o.paced) {
      const auto due = soakStart + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(double(n) / o.fps));
      lateStarts += std::chrono::steady_clock::now() > due;
      std::this_thread::sleep_until(due);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = processCpuMilliseconds();
    render::FusionFrame f;
    FrameRecord rec{n, "", "", 0.0};
    switch (step) {
      case Step::CarmMoving: {
        geometry::CarmPose pose = start;
        pose.primaryDeg += 15.0 * triangle(phase);
        f = unwrapOrThrow(renderReduced(*r.reduced, pose, o.movingFactor, fluoro, blend, o.width, o.height)).value();
        rec.phase = "carm_moving", rec.category = "moving";
        layersChanged = true;
        break;
      }
      case Step::SlabMoving:
        f = unwrapOrThrow(renderReduced(*r.reduced, start, o.movingFactor, fluoro, blend, o.width, o.height)).value();
        rec.phase = "slab_moving", rec.category = "moving";
        layersChanged = true;
        break;
      case Step::Still:
        f = unwrapOrThrow(r.full->render(still, &fluoro, blend, true)).value();
        rec.phase = rec.category = "still";
        layersChanged = false;
        break;
      case Step::FluoroOnly:
        f = unwrapOrThrow(r.full->render(still, &fluoro, blend, false)).value();
        rec.phase = rec.category = "fluoro_only";
        break;
    }
    rec.processCpuMs = processCpuMilliseconds() - cpu0;
    rec.cpuMs = millisecondsSince(t0);
    rec.gpuMs = f.timings.gpuTotalMs;
    rec.meshMs = f.timings.meshMs;
    rec.slabMs = f.timings.slabMs;
    rec.blendMs = f.timings.blendMs;
    rec.copyMs = f.timings.copyMs;
    rec.slices = f.timings.slicesDrawn;
    records.push_back(rec);
    if (n % warmUp == warmUp - 1) {
      rss.push_back({n, residentMiB()});
      if (rss.size() % 10 == 0)
        logInfo("soak: " + std::to_string(n + 1) + " frames, RSS " + std::to_string(rss.back().second) + " MiB");
    }
  }
  const double wallSeconds = millisecondsSince(soakStart) / 1000.0;
  const double stealEnd = machineStealSeconds();

  // Judge the frames after the warm-up, per category, against the no-Vulkan control run right
  // after the soak, paced alike: a category may have at most one percentage point more of its
  // frames over 3x its median than the control has over 3x its own.
  std::map<std::string, std::vector<const FrameRecord*>> judged;
  size_t judgedCount = 0;
  for (const FrameRecord& rec : records)
    if (rec.index >= warmUp) judged[rec.category].push_back(&rec), ++judgedCount;
  const int controlFrames = int(std::min<size_t>(judgedCount, 10000));
  logInfo("soak: control run, " + std::to_string(controlFrames) + " frames");
  const ControlRun control = runSoakControl(controlFrames, o.paced ? o.fps : 0.0);
  nlohmann::json categories = nlohmann::json::object();
  bool noSlowFrame = true, framesOk = true;
  for (const auto& [category, frames] : judged) {
    long slow = 0;
    nlohmann::json c = judge(frames, slow);
    const double excess = double(slow) / double(frames.size()) - control.fractionOver3x();
    c["fraction_over_3x_median"] = double(slow) / double(frames.size());
    c["excess_over_control_points"] = 100.0 * excess;
    c["within_control_plus_1_point"] = excess <= kAllowedExcessOverControl;
    categories[category] = c;
    noSlowFrame = noSlowFrame && slow == 0;
    framesOk = framesOk && excess <= kAllowedExcessOverControl;
  }
  const double rssStart = rss.front().second, rssEnd = rss.back().second;
  double rssMax = 0.0;
  nlohmann::json rssSeries = nlohmann::json::array();
  for (const auto& [frame, mib] : rss) {
    rssMax = std::max(rssMax, mib);
    rssSeries.push_back({frame, mib});
  }
  const double growth = (rssEnd - rssStart) / rssStart, peakGrowth = (rssMax - rssStart) / rssStart;
  const bool memoryOk = peakGrowth <= 0.01;
  nlohmann::json summary = {{"frames", total},
                            {"session_minutes", o.minutes},
                            {"fps", o.fps},
                            {"warm_up_frames", warmUp},
                            {"paced", o.paced},
                            {"late_starts", lateStarts},
                            {"wall_seconds", wallSeconds},
                            {"steal_seconds_all_vcpus", stealStart >= 0 && stealEnd >= 0 ? stealEnd - stealStart : -1.0},
                            {"categories", categories},
                            {"rss_mib", {{"after_warm_up", rssStart}, {"end", rssEnd}, {"max", rssMax},
                                         {"growth_fraction", growth}, {"peak_growth_fraction", peakGrowth},
                                         {"per_cycle", rssSeries}}},
                            {"memory_flat", memoryOk},
                            {"no_frame_over_3x_median", noSlowFrame},
                            {"control", control.json()},
                            {"frame_time_criterion", "share over 3x median <= control's + 1 point, per category"},
                            {"frames_within_control", framesOk},
                            {"width", o.width},
                            {"height", o.height}};
  const std::string dir = o.out + "/";
  for (const Status& st : {writeCsv(records, dir + "soak.csv"), plotFrameTimes(records, dir + "soak_frame_times.png"),
                           writeJsonAtomic(summary, dir + "soak.json")})
    if (!st.ok()) throw std::runtime_error(st.error().message);
  std::printf("%s\n", summary.dump(2).c_str());
  return memoryOk && framesOk ? 0 : 3;
}

}  // namespace af::trace

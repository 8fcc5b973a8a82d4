#include "apps/trace/soak.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "apps/session/frame_helpers.h"
#include "apps/trace/trace_report.h"
#include "core/log.h"
#include "core/timing.h"

namespace af::trace {

using app::geometryFor;
using app::renderReduced;
using app::residentMiB;

namespace {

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
  const auto soakStart = std::chrono::steady_clock::now();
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
    const auto t0 = std::chrono::steady_clock::now();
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

  // Judge the frames after the warm-up, per category.
  std::map<std::string, std::vector<double>> times;
  for (const FrameRecord& rec : records)
    if (rec.index >= warmUp) times[rec.category].push_back(rec.cpuMs);
  nlohmann::json categories = nlohmann::json::object();
  bool framesOk = true;
  for (const auto& [category, values] : times) {
    const Percentiles p = percentiles(values);
    const auto slow = std::count_if(values.begin(), values.end(), [&](double v) { return v > 3.0 * p.p50; });
    framesOk = framesOk && slow == 0;
    categories[category] = {{"frames", p.count}, {"p50_ms", p.p50}, {"p99_ms", p.p99}, {"max_ms", p.max},
                            {"max_over_median", p.max / p.p50}, {"frames_over_3x_median", slow}};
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
                            {"wall_seconds", wallSeconds},
                            {"categories", categories},
                            {"rss_mib", {{"after_warm_up", rssStart}, {"end", rssEnd}, {"max", rssMax},
                                         {"growth_fraction", growth}, {"peak_growth_fraction", peakGrowth},
                                         {"per_cycle", rssSeries}}},
                            {"memory_flat", memoryOk},
                            {"no_frame_over_3x_median", framesOk},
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

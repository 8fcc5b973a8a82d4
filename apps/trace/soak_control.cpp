#include "apps/trace/soak_control.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "apps/session/frame_helpers.h"
#include "core/timing.h"

namespace af::trace {

nlohmann::json ControlRun::json() const {
  return {{"frames", frames}, {"p50_ms", p50Ms}, {"p99_ms", p99Ms}, {"max_ms", maxMs}, {"frames_over_3x_median", over3x},
          {"fraction_over_3x_median", fractionOver3x()}};
}

ControlRun runSoakControl(int frames, double fps, int iterations) {
  std::vector<double> wall;
  wall.reserve(size_t(std::max(frames, 0)));
  double sink = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    if (fps > 0.0)
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double>(double(f) / fps)));
    const auto t0 = std::chrono::steady_clock::now();
    sink += controlFrame(iterations, f);
    wall.push_back(millisecondsSince(t0));
  }
  ControlRun r;
  const app::Percentiles p = app::percentiles(wall);
  r.frames = p.count;
  r.p50Ms = p.p50;
  r.p99Ms = p.p99;
  r.maxMs = p.max;
  r.over3x = long(std::count_if(wall.begin(), wall.end(), [&](double v) { return v > 3.0 * p.p50; }));
  if (!(sink == sink)) r.over3x = -1;  // never: the chain stays finite; keeps `sink` alive
  return r;
}

}  // namespace af::trace

// The soak's no-Vulkan control (issue 17, part 3): fixed arithmetic split over two threads per
// "frame" (about 4.4 ms here, like a fluoroscopy-only frame), with no Vulkan, allocation or
// I/O, timed like a soak frame and paced like it. Whatever share of its frames exceeds 3x
// their median is what the machine alone does to any workload at that moment, so the soak
// judges each category's share against the control's, run in the same process right after it.
// tools/bench/soak_control.cpp times the same frame on its own, with more columns.
#pragma once

#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

namespace af::trace {

inline constexpr int kControlIterations = 260000;  // per thread and frame: about 4.4 ms here

// One control frame: `iterations` steps of a dependent sin() chain on this thread and on a
// helper thread; the result only keeps the work from being optimised away.
inline double controlFrame(int iterations, int frame) {
  auto work = [iterations](double x) {
    for (int i = 0; i < iterations; ++i) x = std::sin(x) * 1.0000001 + 0.5;
    return x;
  };
  double a = 0.0;
  std::thread helper([&] { a = work(double(frame)); });
  const double b = work(double(frame) + 1.0);
  helper.join();
  return a + b;
}

struct ControlRun {
  int frames = 0;
  double p50Ms = 0.0, p99Ms = 0.0, maxMs = 0.0;
  long over3x = 0;
  double fractionOver3x() const { return frames > 0 ? double(over3x) / frames : 0.0; }
  nlohmann::json json() const;
};

// `frames` control frames, back to back (fps 0) or each started at n / fps.
ControlRun runSoakControl(int frames, double fps, int iterations = kControlIterations);

}  // namespace af::trace

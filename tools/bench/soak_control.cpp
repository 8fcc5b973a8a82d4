// Control for the soak's frame-time criterion (docs/RELIABILITY.md): fixed arithmetic split over
// two threads per "frame", timed like a frame, with no Vulkan, allocation or I/O. Whatever share
// of its frames exceeds 3x the median is what this machine's scheduling does to any workload.
//
//   bench_soak_control [frames (20000)] [iterations per thread and frame (260000, ~4.4 ms here)]
// Prints one JSON object.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {
double work(int iterations, double seed) {
  double x = seed;
  for (int i = 0; i < iterations; ++i) x = std::sin(x) * 1.0000001 + 0.5;
  return x;
}
}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int iterations = argc > 2 ? std::atoi(argv[2]) : 260000;
  if (frames < 10 || iterations < 1) {
    std::fprintf(stderr, "bench_soak_control: frames must be >= 10 and iterations >= 1\n");
    return 2;
  }
  std::vector<double> ms;
  ms.reserve(size_t(frames));
  double sink = 0.0;
  for (int f = 0; f < frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    double a = 0.0;
    std::thread helper([&] { a = work(iterations, f); });
    const double b = work(iterations, f + 1);
    helper.join();
    sink += a + b;
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const long slow = std::count_if(ms.begin(), ms.end(), [&](double v) { return v > 3.0 * median; });
  std::printf("{\"frames\": %d, \"p50_ms\": %.4f, \"p99_ms\": %.4f, \"max_ms\": %.4f, \"frames_over_3x_median\": %ld, "
              "\"fraction_over_3x_median\": %.5f, \"checksum\": %.6g}\n",
              frames, median, sorted[size_t(double(sorted.size() - 1) * 0.99)], sorted.back(), slow,
              double(slow) / frames, sink);
  return 0;
}

// Control for the soak's frame-time criterion (docs/RELIABILITY.md): the soak's control frame
// (apps/trace/soak_control.h: fixed arithmetic split over two threads per "frame"), timed like a frame, with no Vulkan, allocation or I/O. Whatever share
// of its frames exceeds 3x the median is what this machine's scheduling does to any workload.
// Each frame is timed twice: wall clock, and the process's CPU time (which on this VM's kernel
// leaves out the steal time the hypervisor reports, see core/timing.h). Frames exceeding 3x the
// median in wall time but not in CPU time were stretched by the machine, not by the work.
// It also counts the slow frames during which the process took a page fault (getrusage): a slow
// frame without one, whose CPU time is stretched as well, lost its time where the guest cannot
// see, in the hypervisor. (Involuntary context switches are no help: nearly every frame has one.)
//
//   bench_soak_control [--frames N (20000)] [--iterations N per thread and frame (260000,
//                      about 4.4 ms here)] [--fps F: start frames at this rate, as a paced
//                      session does; 0 (default) runs them back to back]
// Prints one JSON object.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include <sys/resource.h>

#include <CLI/CLI.hpp>

#include "apps/trace/soak_control.h"
#include "core/steal_time.h"
#include "core/timing.h"

namespace {

struct Stats {
  double p50 = 0, p99 = 0, max = 0;
  long over3x = 0;
};

Stats stats(const std::vector<double>& values) {
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  Stats s;
  s.p50 = sorted[sorted.size() / 2];
  s.p99 = sorted[size_t(double(sorted.size() - 1) * 0.99)];
  s.max = sorted.back();
  s.over3x = std::count_if(values.begin(), values.end(), [&](double v) { return v > 3.0 * s.p50; });
  return s;
}

// Page faults (minor and major) of the whole process so far.
long pageFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt + u.ru_majflt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_soak_control: how often this machine alone stretches a frame past 3x its median"};
  int frameCount = 20000, perThread = af::trace::kControlIterations;
  double fps = 0;
  app.add_option("--frames", frameCount, "frames to time")->check(CLI::Range(10, 10000000));
  app.add_option("--iterations", perThread, "arithmetic iterations per thread and frame (260000: about 4.4 ms here)")
      ->check(CLI::Range(1, 1000000000));
  app.add_option("--fps", fps, "start frames at this rate, as a paced session does; 0: back to back")
      ->check(CLI::Range(0.0, 1000.0));
  CLI11_PARSE(app, argc, argv);
  std::vector<double> wallMs, cpuMs;
  std::vector<long> faults;  // page faults during each frame
  wallMs.reserve(size_t(frameCount));
  cpuMs.reserve(size_t(frameCount));
  faults.reserve(size_t(frameCount));
  double sink = 0.0;
  long late = 0;  // paced frames that could not start on time
  const double steal0 = af::machineStealSeconds();
  const auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < frameCount; ++f) {
    if (fps > 0) {
      const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(double(f) / fps));
      if (std::chrono::steady_clock::now() > due) ++late;
      std::this_thread::sleep_until(due);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = af::processCpuMilliseconds();
    const long faults0 = pageFaults();
    sink += af::trace::controlFrame(perThread, f);
    cpuMs.push_back(af::processCpuMilliseconds() - c0);
    wallMs.push_back(af::millisecondsSince(t0));
    faults.push_back(pageFaults() - faults0);
  }
  const double wallSeconds = af::millisecondsSince(start) / 1000.0;
  const double stealSeconds = af::machineStealSeconds() - steal0;
  const Stats w = stats(wallMs), c = stats(cpuMs);
  long wallOnly = 0;  // over 3x in wall time, not in CPU time: the machine stretched the frame
  long slowWithFaults = 0, otherWithFaults = 0;
  for (size_t i = 0; i < wallMs.size(); ++i) {
    const bool slow = wallMs[i] > 3.0 * w.p50;
    wallOnly += slow && cpuMs[i] <= 3.0 * c.p50;
    (slow ? slowWithFaults : otherWithFaults) += faults[i] > 0;
  }
  std::printf("{\"frames\": %d, \"fps\": %g, \"late_starts\": %ld, \"wall_seconds\": %.2f, "
              "\"steal_seconds_all_vcpus\": %.2f,\n"
              " \"wall\": {\"p50_ms\": %.4f, \"p99_ms\": %.4f, \"max_ms\": %.4f, \"frames_over_3x_median\": %ld, "
              "\"fraction_over_3x_median\": %.5f},\n"
              " \"process_cpu\": {\"p50_ms\": %.4f, \"p99_ms\": %.4f, \"max_ms\": %.4f, \"frames_over_3x_median\": %ld, "
              "\"fraction_over_3x_median\": %.5f},\n"
              " \"over_3x_in_wall_time_only\": %ld,\n"
              " \"slow_frames_with_page_faults\": %ld, \"other_frames_with_page_faults\": %ld,\n"
              " \"checksum\": %.6g}\n",
              frameCount, fps, late, wallSeconds, stealSeconds, w.p50, w.p99, w.max, w.over3x, double(w.over3x) / frameCount, c.p50, c.p99,
              c.max, c.over3x, double(c.over3x) / frameCount, wallOnly, slowWithFaults, otherWithFaults, sink);
  return 0;
}

// Wall-clock intervals for the timing fields every command, benchmark and renderer reports, and
// the process's CPU time (all threads, lavapipe's rasterizer threads included).
#pragma once

#include <chrono>
#include <ctime>

namespace af {

inline double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// CPU time used by every thread of this process so far. On a virtual machine whose kernel
// accounts steal time (CONFIG_PARAVIRT_TIME_ACCOUNTING), the steal the hypervisor reports is not
// counted; time it takes without reporting it still is (docs/RELIABILITY.md, soak).
inline double processCpuMilliseconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

}  // namespace af

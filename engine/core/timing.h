// Wall-clock intervals for the timing fields every command, benchmark and renderer reports.
#pragma once

#include <chrono>

namespace af {

inline double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace af

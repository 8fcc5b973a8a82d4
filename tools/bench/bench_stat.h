// Min and median of repeated timings, as the benchmarks print them.
#pragma once

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

namespace af::bench {

struct Stat {
  std::vector<double> v;
  nlohmann::json json() const {
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    return {{"min_ms", s.front()}, {"median_ms", s[s.size() / 2]}};
  }
};

}  // namespace af::bench

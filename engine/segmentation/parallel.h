// Minimal fork-join helper for the segmentation passes. Work is split into fixed chunks handed
// out dynamically; every pass writes to positions that do not depend on which thread ran a
// chunk, so results are identical for any thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "core/input_range.h"

namespace af::seg {

// Worker threads a user asks for (docs/INPUT_RANGES.md; `segment --threads`, `analyze --threads`).
inline constexpr InputRange kWorkerThreadsRange{0.0, 1024.0, "",
                                                "0: every core; more workers than cores only cost time and memory",
                                                true};

// 0 means std::thread::hardware_concurrency(); always at least 1.
inline int resolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : int(hw);
}

// Calls body(begin, end) over [0, count) in chunks of `chunk` items on up to `threads` threads.
template <typename Body>
void parallelChunks(int64_t count, int64_t chunk, int threads, const Body& body) {
  if (count <= 0) return;
  chunk = std::max<int64_t>(1, chunk);
  const int64_t chunks = (count + chunk - 1) / chunk;
  const int workers = int(std::min<int64_t>(std::max(1, threads), chunks));
  std::atomic<int64_t> next{0};
  auto run = [&] {
    for (int64_t c = next.fetch_add(1); c < chunks; c = next.fetch_add(1))
      body(c * chunk, std::min(count, (c + 1) * chunk));
  };
  if (workers == 1) {
    run();
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(size_t(workers - 1));
  for (int t = 1; t < workers; ++t) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
}

}  // namespace af::seg

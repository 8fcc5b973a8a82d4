#include "segmentation/hysteresis.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "segmentation/parallel.h"
#include "segmentation/stored_threshold.h"
#include "segmentation/thresholds.h"

namespace af::seg {

namespace {

// State map values (the label volume's bytes are the state map while segmenting): a seed is
// final at once (1), candidates (2) become 1 when reached and are reset to 0 from their list,
// so no pass over the whole volume follows the flood.
constexpr uint8_t kBackground = 0, kVessel = 1, kCandidate = 2, kKept = 3;

template <typename T>
void classifyRange(const T* __restrict data, uint8_t* __restrict state, int64_t n, detail::StoredAtLeast<T> lower,
                   detail::StoredAtLeast<T> upper) {
  for (int64_t i = 0; i < n; ++i) {
    const uint8_t l = uint8_t(lower.contains(data[i])), u = uint8_t(upper.contains(data[i]));
    state[i] = uint8_t(l << (1 - u));  // u: 1 (seed), l only: 2 (candidate), else 0
  }
}

template <typename T>
void classify(const Volume& volume, const HysteresisOptions& o, int threads, uint8_t* state,
              std::vector<uint32_t>& seeds, std::vector<uint32_t>& candidates) {
  const auto atLower = detail::storedAtLeast<T>(volume, o.lower);
  const auto atUpper = detail::storedAtLeast<T>(volume, o.upper);
  const T* data = volume.data<T>();
  const int64_t n = volume.voxelCount();
  const int64_t chunk = 1 << 18;
  const int64_t chunks = (n + chunk - 1) / chunk;
  std::vector<std::vector<uint32_t>> chunkSeeds(static_cast<size_t>(chunks)), chunkCandidates(static_cast<size_t>(chunks));
  parallelChunks(n, chunk, threads, [&](int64_t b, int64_t e) {
    classifyRange(data + b, state + b, e - b, atLower, atUpper);
    std::vector<uint32_t>& seedOut = chunkSeeds[size_t(b / chunk)];
    std::vector<uint32_t>& candOut = chunkCandidates[size_t(b / chunk)];
    int64_t i = b;
    for (; i + 8 <= e; i += 8) {  // vessels are sparse: skip empty 8-byte words
      uint64_t word;
      std::memcpy(&word, state + i, 8);
      if (word == 0) continue;
      for (int64_t x = i; x < i + 8; ++x) {
        if (state[x] == kVessel) seedOut.push_back(uint32_t(x));
        else if (state[x] == kCandidate) candOut.push_back(uint32_t(x));
      }
    }
    for (; i < e; ++i) {
      if (state[i] == kVessel) seedOut.push_back(uint32_t(i));
      else if (state[i] == kCandidate) candOut.push_back(uint32_t(i));
    }
  });
  for (size_t c = 0; c < chunkSeeds.size(); ++c) {
    seeds.insert(seeds.end(), chunkSeeds[c].begin(), chunkSeeds[c].end());
    candidates.insert(candidates.end(), chunkCandidates[c].begin(), chunkCandidates[c].end());
  }
}

// Keeps the components of vessel voxels with at least minVoxels voxels; `vessels` lists them.
void removeSmallComponents(uint8_t* state, const Dims3& dims, const HysteresisOptions& o,
                           const std::vector<uint32_t>& vessels, HysteresisResult& r) {
  std::vector<uint32_t> queue, kept;
  r.components = 0;
  std::vector<uint32_t> sorted = vessels;  // components numbered by their first voxel
  std::sort(sorted.begin(), sorted.end());
  for (uint32_t v : sorted) {
    if (state[v] != kVessel) continue;
    state[v] = kKept;
    queue.assign(1, v);
    detail::floodFill(state, dims, o.connectivity, kVessel, kKept, queue);
    if (int64_t(queue.size()) < o.minComponentVoxels) {
      for (uint32_t x : queue) state[x] = kBackground;
      ++r.removedComponents;
      r.removedVoxels += int64_t(queue.size());
    } else {
      ++r.components;
      kept.insert(kept.end(), queue.begin(), queue.end());
    }
  }
  for (uint32_t x : kept) state[x] = kVessel;
}

}  // namespace

Result<HysteresisResult> hysteresisSegment(const Volume& volume, const HysteresisOptions& o) {
  if (volume.voxelCount() <= 0 || volume.bytes().size() != size_t(volume.voxelCount()) * volume.voxelSize())
    return makeError(ErrorCode::InvalidArgument, "hysteresis: the volume is empty");
  AF_TRY(validateThresholds(o.lower, o.upper));
  if (o.minComponentVoxels < 0)
    return makeError(ErrorCode::InvalidArgument, "hysteresis: the minimum component size must not be negative");
  const int threads = resolveThreads(o.threads);

  HysteresisResult r;
  AF_ASSIGN(r.labels, Volume::create(volume.dims(), VoxelType::UInt8, volume.worldFromVoxel()));
  uint8_t* state = r.labels.data<uint8_t>();
  std::vector<uint32_t> queue, candidates;
  switch (volume.type()) {
    case VoxelType::UInt8: classify<uint8_t>(volume, o, threads, state, queue, candidates); break;
    case VoxelType::Int16: classify<int16_t>(volume, o, threads, state, queue, candidates); break;
    case VoxelType::UInt16: classify<uint16_t>(volume, o, threads, state, queue, candidates); break;
    case VoxelType::Float32: classify<float>(volume, o, threads, state, queue, candidates); break;
  }
  r.seedVoxels = int64_t(queue.size());
  r.candidateVoxels = int64_t(candidates.size());
  detail::floodFill(state, volume.dims(), o.connectivity, kCandidate, kVessel, queue);
  r.vesselVoxels = int64_t(queue.size());
  for (uint32_t c : candidates)
    if (state[c] == kCandidate) state[c] = kBackground;
  if (o.minComponentVoxels > 0) {
    removeSmallComponents(state, volume.dims(), o, queue, r);
    r.vesselVoxels -= r.removedVoxels;
  }
  return r;
}

}  // namespace af::seg

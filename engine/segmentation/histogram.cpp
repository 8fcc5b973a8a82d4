#include "segmentation/histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "segmentation/parallel.h"

namespace af::seg {

namespace {

// One contiguous share per thread: each thread fills one sub-histogram, merged once.
int64_t shareOf(const Volume& volume, int threads) { return (volume.voxelCount() + threads - 1) / threads; }

// Counts per stored value of an integer type, offset by the type's minimum. Four interleaved
// sub-histograms keep runs of equal values (a uniform background) from serialising increments.
template <typename T>
std::vector<uint64_t> storedCounts(const Volume& volume, int threads) {
  constexpr int64_t span = int64_t(std::numeric_limits<T>::max()) - int64_t(std::numeric_limits<T>::min()) + 1;
  constexpr int64_t offset = -int64_t(std::numeric_limits<T>::min());
  std::vector<uint64_t> total(size_t(span), 0);
  std::mutex merge;
  const T* data = volume.data<T>();
  parallelChunks(volume.voxelCount(), shareOf(volume, threads), threads, [&](int64_t b, int64_t e) {
    std::vector<uint32_t> sub(size_t(4 * span), 0);
    int64_t i = b;
    for (; i + 4 <= e; i += 4) {
      ++sub[size_t(int64_t(data[i]) + offset)];
      ++sub[size_t(span + int64_t(data[i + 1]) + offset)];
      ++sub[size_t(2 * span + int64_t(data[i + 2]) + offset)];
      ++sub[size_t(3 * span + int64_t(data[i + 3]) + offset)];
    }
    for (; i < e; ++i) ++sub[size_t(int64_t(data[i]) + offset)];
    std::lock_guard<std::mutex> lock(merge);
    for (int64_t v = 0; v < span; ++v)
      total[size_t(v)] += uint64_t(sub[size_t(v)]) + sub[size_t(span + v)] + sub[size_t(2 * span + v)] +
                          sub[size_t(3 * span + v)];
  });
  return total;
}

template <typename T>
Result<Histogram> integerHistogram(const Volume& volume, int maxBins, int threads) {
  const std::vector<uint64_t> counts = storedCounts<T>(volume, threads);
  const int64_t typeMin = int64_t(std::numeric_limits<T>::min());
  int64_t lo = 0, hi = int64_t(counts.size()) - 1;
  while (lo < hi && counts[size_t(lo)] == 0) ++lo;
  while (hi > lo && counts[size_t(hi)] == 0) --hi;
  const int64_t values = hi - lo + 1;
  const int64_t group = (values + maxBins - 1) / maxBins;
  const int64_t bins = (values + group - 1) / group;
  const double slope = volume.rescaleSlope(), intercept = volume.rescaleIntercept();
  Histogram h;
  h.counts.assign(size_t(bins), 0);
  h.binWidth = std::fabs(slope) * double(group);
  // Bin b covers stored values [lo + b*group, lo + (b+1)*group - 1], i.e. physical
  // [v - |s|/2, v_last + |s|/2]; a negative slope reverses the order.
  const double firstStored = double(lo + typeMin) - 0.5;
  const double lastStored = double(lo + typeMin + bins * group) - 0.5;
  h.minValue = slope > 0.0 ? slope * firstStored + intercept : slope * lastStored + intercept;
  for (int64_t v = lo; v <= hi; ++v) {
    const int64_t b = (v - lo) / group;
    h.counts[size_t(slope > 0.0 ? b : bins - 1 - b)] += counts[size_t(v)];
    h.total += counts[size_t(v)];
  }
  return h;
}

Result<Histogram> floatHistogram(const Volume& volume, int maxBins, int threads) {
  const float* data = volume.data<float>();
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  std::mutex merge;
  parallelChunks(volume.voxelCount(), shareOf(volume, threads), threads, [&](int64_t b, int64_t e) {
    float l = std::numeric_limits<float>::infinity(), h = -l;
    for (int64_t i = b; i < e; ++i)
      if (std::isfinite(data[i])) {
        l = std::min(l, data[i]);
        h = std::max(h, data[i]);
      }
    std::lock_guard<std::mutex> lock(merge);
    lo = std::min(lo, l);
    hi = std::max(hi, h);
  });
  if (!(lo <= hi)) return makeError(ErrorCode::InvalidArgument, "histogram: the volume has no finite voxel");
  const double slope = volume.rescaleSlope(), intercept = volume.rescaleIntercept();
  const double plo = std::min(slope * lo, slope * hi) + intercept, phi = std::max(slope * lo, slope * hi) + intercept;
  Histogram h;
  h.counts.assign(size_t(maxBins), 0);
  const double width = phi > plo ? (phi - plo) / double(maxBins) : 1.0;
  h.minValue = phi > plo ? plo : plo - 0.5 * maxBins;
  h.binWidth = width;
  parallelChunks(volume.voxelCount(), shareOf(volume, threads), threads, [&](int64_t b, int64_t e) {
    std::vector<uint64_t> sub(size_t(maxBins), 0);
    uint64_t n = 0;
    for (int64_t i = b; i < e; ++i) {
      if (!std::isfinite(data[i])) continue;
      const double v = slope * double(data[i]) + intercept;
      const int64_t bin = std::clamp<int64_t>(int64_t((v - h.minValue) / width), 0, maxBins - 1);
      ++sub[size_t(bin)];
      ++n;
    }
    std::lock_guard<std::mutex> lock(merge);
    for (int v = 0; v < maxBins; ++v) h.counts[size_t(v)] += sub[size_t(v)];
    h.total += n;
  });
  return h;
}

}  // namespace

Result<Histogram> physicalHistogram(const Volume& volume, int maxBins, int threads) {
  if (volume.voxelCount() <= 0 || volume.bytes().size() != size_t(volume.voxelCount()) * volume.voxelSize())
    return makeError(ErrorCode::InvalidArgument, "histogram: the volume is empty");
  if (maxBins < 16) return makeError(ErrorCode::InvalidArgument, "histogram: at least 16 bins are needed");
  threads = resolveThreads(threads);
  switch (volume.type()) {
    case VoxelType::UInt8: return integerHistogram<uint8_t>(volume, maxBins, threads);
    case VoxelType::Int16: return integerHistogram<int16_t>(volume, maxBins, threads);
    case VoxelType::UInt16: return integerHistogram<uint16_t>(volume, maxBins, threads);
    case VoxelType::Float32: return floatHistogram(volume, maxBins, threads);
  }
  return makeError(ErrorCode::Unsupported, "histogram: unknown voxel type");
}

namespace {
template <typename T>
double noiseSigma(const Volume& volume) {
  const T* data = volume.data<T>();
  const int64_t n = volume.voxelCount(), nx = volume.dims().x;
  if (nx < 2) return 0.0;
  constexpr int64_t kSamples = 1 << 18;
  // An odd stride so the samples walk through every x position.
  const int64_t stride = std::max<int64_t>(1, (n / kSamples) | 1);
  std::vector<double> diffs;
  diffs.reserve(size_t(kSamples) + 1);
  for (int64_t p = 0; p + 1 < n; p += stride) {
    if (p % nx == nx - 1) continue;
    const double d = std::fabs(double(data[p + 1]) - double(data[p]));
    if (std::isfinite(d)) diffs.push_back(d);
  }
  if (diffs.empty()) return 0.0;
  const size_t mid = diffs.size() / 2;
  std::nth_element(diffs.begin(), diffs.begin() + std::ptrdiff_t(mid), diffs.end());
  return std::fabs(volume.rescaleSlope()) * diffs[mid] / (0.6745 * std::sqrt(2.0));
}
}  // namespace

double estimateNoiseSigma(const Volume& volume) {
  if (volume.voxelCount() <= 0 || volume.bytes().size() != size_t(volume.voxelCount()) * volume.voxelSize()) return 0.0;
  switch (volume.type()) {
    case VoxelType::UInt8: return noiseSigma<uint8_t>(volume);
    case VoxelType::Int16: return noiseSigma<int16_t>(volume);
    case VoxelType::UInt16: return noiseSigma<uint16_t>(volume);
    case VoxelType::Float32: return noiseSigma<float>(volume);
  }
  return 0.0;
}

}  // namespace af::seg

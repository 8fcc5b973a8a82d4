#include "registration/cpu_metric.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "core/sampling.h"

namespace af::registration {

CpuMetricEvaluator::CpuMetricEvaluator(std::shared_ptr<const MetricLevel> level, int threads)
    : level_(std::move(level)) {
  threads_ = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

Result<JointHistogram> CpuMetricEvaluator::histogram(const Mat4& movingFromFixed) {
  if (!allFinite(movingFromFixed))
    return makeError(ErrorCode::NumericalFailure, "transform holds NaN or inf");
  const MetricLevel& L = *level_;
  const SampleLattice& lat = L.lattice;
  const HistogramSpec& spec = L.spec;
  const int bins = spec.bins;
  const Mat4 tcFromVoxel = movingTextureFromFixedVoxel(L, movingFromFixed);
  const Dims3& md = L.moving.dims();
  const double movingScale = double(bins - 1) / (spec.movingRange.max - spec.movingRange.min);
  const double weightOne = double(spec.weightOne);
  const int64_t rows = lat.dims.y * lat.dims.z;

  struct Partial {
    std::vector<uint64_t> counts;
    int64_t outside = 0;
  };
  const int threads = int(std::min<int64_t>(threads_, std::max<int64_t>(1, rows)));
  std::vector<Partial> partials(static_cast<size_t>(threads));
  auto work = [&](int t) {
    Partial& part = partials[size_t(t)];
    part.counts.assign(size_t(bins) * size_t(bins), 0);
    for (int64_t row = t; row < rows; row += threads) {
      const int64_t j = row % lat.dims.y, k = row / lat.dims.y;
      for (int64_t i = 0; i < lat.dims.x; ++i) {
        const uint8_t fixedBin = L.fixedBins[size_t(row * lat.dims.x + i)];
        if (fixedBin >= bins) continue;  // outside the fixed mask
        const auto v = lat.fixedPoint(i, j, k);
        const Vec4 tc = tcFromVoxel * Vec4(v[0], v[1], v[2], 1.0);
        if (tc.x < 0.0 || tc.y < 0.0 || tc.z < 0.0 || tc.x > 1.0 || tc.y > 1.0 || tc.z > 1.0) {
          ++part.outside;
          continue;
        }
        const Vec3 movingVoxel(tc.x * double(md.x) - 0.5, tc.y * double(md.y) - 0.5, tc.z * double(md.z) - 0.5);
        const double value = sampleTrilinear(L.moving, movingVoxel);
        const double tb = std::clamp((value - spec.movingRange.min) * movingScale, 0.0, double(bins - 1));
        const int b0 = std::min(int(tb), bins - 2);
        const uint64_t w1 = uint64_t(std::floor((tb - double(b0)) * weightOne + 0.5));
        const size_t cell = size_t(fixedBin) * size_t(bins) + size_t(b0);
        part.counts[cell] += spec.weightOne - w1;
        part.counts[cell + 1] += w1;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();

  JointHistogram h;
  h.bins = bins;
  h.weightOne = spec.weightOne;
  h.samples = L.sampleCount;
  h.counts.assign(size_t(bins) * size_t(bins), 0);
  for (const Partial& p : partials) {
    h.outside += p.outside;
    for (size_t c = 0; c < h.counts.size(); ++c) h.counts[c] += p.counts[c];
  }
  return h;
}

}  // namespace af::registration

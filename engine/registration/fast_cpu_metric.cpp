#include "registration/fast_cpu_metric.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace af::registration {

FastCpuMetricEvaluator::FastCpuMetricEvaluator(std::shared_ptr<const MetricLevel> level, int threads)
    : level_(std::move(level)) {
  threads_ = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  const Volume& m = level_->moving;
  moving_.resize(size_t(m.voxelCount()));
  const double slope = m.rescaleSlope(), intercept = m.rescaleIntercept();
  for (int64_t i = 0; i < m.voxelCount(); ++i) moving_[size_t(i)] = float(slope * m.storedAt(i) + intercept);
  // Only the sampled points (all of them without a mask), with their fixed bins beside them.
  const MetricLevel& L = *level_;
  const SampleLattice& lat = L.lattice;
  const int64_t n = L.masked ? int64_t(L.sampledPoints.size()) : lat.count();
  points_.resize(size_t(n));
  bins_.resize(size_t(n));
  for (int64_t s = 0; s < n; ++s) {
    const int64_t index = L.masked ? int64_t(L.sampledPoints[size_t(s)]) : s;
    const int64_t i = index % lat.dims.x, row = index / lat.dims.x;
    const auto v = lat.fixedPoint(i, row % lat.dims.y, row / lat.dims.y);
    points_[size_t(s)] = {float(v[0]), float(v[1]), float(v[2])};
    bins_[size_t(s)] = L.fixedBins[size_t(index)];
  }
}

Result<JointHistogram> FastCpuMetricEvaluator::histogram(const Mat4& movingFromFixed) {
  if (!allFinite(movingFromFixed)) return makeError(ErrorCode::NumericalFailure, "transform holds NaN or inf");
  const MetricLevel& L = *level_;
  const int bins = L.spec.bins;
  const Dims3& md = L.moving.dims();
  // Moving voxel coordinate of fixed voxel v: M v + o (float, like the GPU's texture position).
  const Mat4 voxelFromFixedVoxel = L.moving.voxelFromWorld() * movingFromFixed * L.fixed.worldFromVoxel();
  float a[3][4];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a[r][c] = float(voxelFromFixedVoxel[c][r]);
  const float lo = -0.5f, hi[3] = {float(md.x) - 0.5f, float(md.y) - 0.5f, float(md.z) - 0.5f};
  const float maxIdx[3] = {float(md.x - 1), float(md.y - 1), float(md.z - 1)};
  const float scale = float(double(bins - 1) / (L.spec.movingRange.max - L.spec.movingRange.min));
  const float offset = float(-L.spec.movingRange.min) * scale;
  const float weightOne = float(L.spec.weightOne);
  const int64_t points = int64_t(points_.size()), sx = md.x, sxy = md.x * md.y;
  const float* vol = moving_.data();

  const int threads = int(std::min<int64_t>(threads_, std::max<int64_t>(1, points / 4096)));
  // Per-thread histograms live in the evaluator: allocating and freeing them per evaluation
  // made glibc hand the heap top back and fault the pages in again (a fifth of the time of the
  // coarse level's 1,400 evaluations of 18,000 samples in a perf profile of the trust benchmark).
  std::vector<std::vector<uint64_t>>& partial = partial_;
  partial.resize(size_t(threads));
  std::vector<int64_t> outside(size_t(threads), 0);
  auto work = [&](int t) {
    std::vector<uint64_t>& h = partial[size_t(t)];
    h.assign(size_t(bins) * size_t(bins), 0);
    // Contiguous shares of the points (x fastest) per thread keep each thread's reads local.
    const int64_t first = points * t / threads, last = points * (t + 1) / threads;
    for (int64_t s = first; s < last; ++s) {
      const uint8_t fixedBin = bins_[size_t(s)];
      const std::array<float, 3>& fv = points_[size_t(s)];
      float p[3];
      bool in = true;
      for (int r = 0; r < 3; ++r) {
        p[r] = a[r][0] * fv[0] + a[r][1] * fv[1] + a[r][2] * fv[2] + a[r][3];
        in = in && p[r] >= lo && p[r] <= hi[r];
      }
      if (!in) {
        ++outside[size_t(t)];
        continue;
      }
      int64_t i0[3], step[3];
      float f[3];
      for (int r = 0; r < 3; ++r) {
        const float c = std::clamp(p[r], 0.0f, maxIdx[r]);
        const float fl = std::floor(c);
        i0[r] = int64_t(fl);
        f[r] = c - fl;
        step[r] = i0[r] + 1 < (r == 0 ? md.x : (r == 1 ? md.y : md.z)) ? 1 : 0;
      }
      const float* b = vol + i0[0] + sx * i0[1] + sxy * i0[2];
      const int64_t dx = step[0], dy = step[1] * sx, dz = step[2] * sxy;
      const float c00 = b[0] + (b[dx] - b[0]) * f[0], c10 = b[dy] + (b[dy + dx] - b[dy]) * f[0];
      const float c01 = b[dz] + (b[dz + dx] - b[dz]) * f[0], c11 = b[dz + dy] + (b[dz + dy + dx] - b[dz + dy]) * f[0];
      const float c0 = c00 + (c10 - c00) * f[1], c1 = c01 + (c11 - c01) * f[1];
      const float value = c0 + (c1 - c0) * f[2];
      const float tb = std::clamp(value * scale + offset, 0.0f, float(bins - 1));
      const int b0 = std::min(int(tb), bins - 2);
      const uint32_t w1 = uint32_t((tb - float(b0)) * weightOne + 0.5f);
      const size_t cell = size_t(fixedBin) * size_t(bins) + size_t(b0);
      h[cell] += L.spec.weightOne - w1;
      h[cell + 1] += w1;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();

  JointHistogram out;
  out.bins = bins;
  out.weightOne = L.spec.weightOne;
  out.samples = L.sampleCount;
  out.counts.assign(size_t(bins) * size_t(bins), 0);
  for (int t = 0; t < threads; ++t) {
    out.outside += outside[size_t(t)];
    for (size_t c = 0; c < out.counts.size(); ++c) out.counts[c] += partial[size_t(t)][c];
  }
  return out;
}

}  // namespace af::registration

#include "registration/fast_cpu_metric.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace af::registration {

FastCpuMetricEvaluator::FastCpuMetricEvaluator(std::shared_ptr<const MetricLevel> level, int threads)
    : level_(std::move(level)) {
  threads_ = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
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

namespace {
// What one evaluation's threads share: the affine map from fixed to moving voxel coordinates
// and the map from a stored moving value to its bin coordinate.
struct Sampling {
  float a[3][4];
  float lo, hi[3], maxIdx[3];
  float scale, offset;  // bin coordinate of stored value v: v * scale + offset
  int64_t dims[3];
  int bins;
  uint32_t weightOne;
};

// Adds points [first, last) to h. T is the moving volume's stored type: interpolating stored
// values and rescaling after is the same linear map as rescaling first, and reading the volume
// as stored keeps it at 1-2 bytes a voxel instead of a float copy (fewer cache misses on the
// finest level's strided lattice, where every sample lands in another cache line).
template <typename T>
int64_t accumulate(const Sampling& g, const T* vol, const std::array<float, 3>* points, const uint8_t* fixedBins,
                   int64_t first, int64_t last, uint64_t* h) {
  const int64_t sx = g.dims[0], sxy = g.dims[0] * g.dims[1];
  int64_t outside = 0;
  for (int64_t s = first; s < last; ++s) {
    const std::array<float, 3>& fv = points[s];
    float p[3];
    bool in = true;
    for (int r = 0; r < 3; ++r) {
      p[r] = g.a[r][0] * fv[0] + g.a[r][1] * fv[1] + g.a[r][2] * fv[2] + g.a[r][3];
      in = in && p[r] >= g.lo && p[r] <= g.hi[r];
    }
    if (!in) {
      ++outside;
      continue;
    }
    int64_t i0[3], step[3];
    float f[3];
    for (int r = 0; r < 3; ++r) {
      const float c = std::clamp(p[r], 0.0f, g.maxIdx[r]);
      const float fl = std::floor(c);
      i0[r] = int64_t(fl);
      f[r] = c - fl;
      step[r] = i0[r] + 1 < g.dims[r] ? 1 : 0;
    }
    const T* b = vol + i0[0] + sx * i0[1] + sxy * i0[2];
    const int64_t dx = step[0], dy = step[1] * sx, dz = step[2] * sxy;
    auto at = [b](int64_t o) { return float(b[o]); };
    const float c00 = at(0) + (at(dx) - at(0)) * f[0], c10 = at(dy) + (at(dy + dx) - at(dy)) * f[0];
    const float c01 = at(dz) + (at(dz + dx) - at(dz)) * f[0], c11 = at(dz + dy) + (at(dz + dy + dx) - at(dz + dy)) * f[0];
    const float c0 = c00 + (c10 - c00) * f[1], c1 = c01 + (c11 - c01) * f[1];
    const float value = c0 + (c1 - c0) * f[2];
    const float tb = std::clamp(value * g.scale + g.offset, 0.0f, float(g.bins - 1));
    const int b0 = std::min(int(tb), g.bins - 2);
    const uint32_t w1 = uint32_t((tb - float(b0)) * float(g.weightOne) + 0.5f);
    const size_t cell = size_t(fixedBins[s]) * size_t(g.bins) + size_t(b0);
    h[cell] += g.weightOne - w1;
    h[cell + 1] += w1;
  }
  return outside;
}
}  // namespace

Result<JointHistogram> FastCpuMetricEvaluator::histogram(const Mat4& movingFromFixed) {
  if (!allFinite(movingFromFixed)) return makeError(ErrorCode::NumericalFailure, "transform holds NaN or inf");
  const MetricLevel& L = *level_;
  const int bins = L.spec.bins;
  const Volume& mv = L.moving;
  const Dims3& md = mv.dims();
  Sampling g{};
  // Moving voxel coordinate of fixed voxel v: M v + o (float, like the GPU's texture position).
  const Mat4 voxelFromFixedVoxel = mv.voxelFromWorld() * movingFromFixed * L.fixed.worldFromVoxel();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) g.a[r][c] = float(voxelFromFixedVoxel[c][r]);
  g.lo = -0.5f;
  g.dims[0] = md.x;
  g.dims[1] = md.y;
  g.dims[2] = md.z;
  for (int r = 0; r < 3; ++r) {
    g.hi[r] = float(g.dims[r]) - 0.5f;
    g.maxIdx[r] = float(g.dims[r] - 1);
  }
  // Bin coordinate of a physical value u: (u - min) * k; of a stored value v: (slope v + intercept - min) * k.
  const double k = double(bins - 1) / (L.spec.movingRange.max - L.spec.movingRange.min);
  g.scale = float(mv.rescaleSlope() * k);
  g.offset = float((mv.rescaleIntercept() - L.spec.movingRange.min) * k);
  g.bins = bins;
  g.weightOne = L.spec.weightOne;
  const int64_t points = int64_t(points_.size());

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
    const auto* pts = points_.data();
    const uint8_t* fb = bins_.data();
    switch (mv.type()) {
      case VoxelType::UInt8: outside[size_t(t)] = accumulate(g, mv.data<uint8_t>(), pts, fb, first, last, h.data()); break;
      case VoxelType::Int16: outside[size_t(t)] = accumulate(g, mv.data<int16_t>(), pts, fb, first, last, h.data()); break;
      case VoxelType::UInt16: outside[size_t(t)] = accumulate(g, mv.data<uint16_t>(), pts, fb, first, last, h.data()); break;
      case VoxelType::Float32: outside[size_t(t)] = accumulate(g, mv.data<float>(), pts, fb, first, last, h.data()); break;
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

#include "render/reference/reference_sampling.h"

#include <algorithm>
#include <cmath>

#include "render/volume/transfer_tables.h"

namespace af::render::reference {

namespace {

// Uniform cubic B-spline on one axis: taps floor(p) - 1 .. floor(p) + 2, each clamped to
// [0, n-1]; weights of the basis at the fraction f (they sum to 1, so constants reproduce).
struct CubicAxis {
  std::array<int64_t, 4> index;
  std::array<double, 4> weight;
};

CubicAxis cubicAxis(double p, int64_t n) {
  const double base = std::floor(p);
  const double f = p - base, f2 = f * f, f3 = f2 * f;
  CubicAxis a;
  a.weight = {(1.0 - 3.0 * f + 3.0 * f2 - f3) / 6.0, (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0,
              (1.0 + 3.0 * f + 3.0 * f2 - 3.0 * f3) / 6.0, f3 / 6.0};
  const int64_t b = int64_t(base);
  for (int k = 0; k < 4; ++k) a.index[size_t(k)] = std::clamp<int64_t>(b - 1 + k, 0, n - 1);
  return a;
}

}  // namespace

int64_t nearestIndex(double p, int64_t n) {
  // Clamp in double first: a coordinate far outside would overflow the integer conversion.
  const double c = std::clamp(std::floor(p + 0.5), 0.0, double(n - 1));
  return int64_t(c);
}

ScalarGrid ScalarGrid::fromVolume(const Volume& volume) {
  ScalarGrid g;
  g.dims_ = volume.dims();
  g.values_.resize(size_t(volume.voxelCount()));
  const double slope = volume.rescaleSlope(), intercept = volume.rescaleIntercept();
  for (int64_t i = 0; i < volume.voxelCount(); ++i) g.values_[size_t(i)] = slope * volume.storedAt(i) + intercept;
  return g;
}

double ScalarGrid::nearest(const Vec3& p) const {
  const int64_t i = nearestIndex(p.x, dims_.x), j = nearestIndex(p.y, dims_.y), k = nearestIndex(p.z, dims_.z);
  return values_[size_t(i + dims_.x * (j + dims_.y * k))];
}

double ScalarGrid::cubic(const Vec3& p) const {
  const CubicAxis x = cubicAxis(p.x, dims_.x), y = cubicAxis(p.y, dims_.y), z = cubicAxis(p.z, dims_.z);
  double v = 0.0;
  for (size_t c = 0; c < 4; ++c) {
    const int64_t zOff = z.index[c] * dims_.x * dims_.y;
    double plane = 0.0;
    for (size_t b = 0; b < 4; ++b) {
      const double* row = values_.data() + zOff + y.index[b] * dims_.x;
      const double line = x.weight[0] * row[x.index[0]] + x.weight[1] * row[x.index[1]] +
                          x.weight[2] * row[x.index[2]] + x.weight[3] * row[x.index[3]];
      plane += y.weight[b] * line;
    }
    v += z.weight[c] * plane;
  }
  return v;
}

Vec3 ScalarGrid::gradientVoxel(const Vec3& p, Interpolation interp, GradientOperator op) const {
  if (op == GradientOperator::CentralDifference) {
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      Vec3 e(0.0);
      e[a] = 1.0;
      g[a] = 0.5 * (sample(p + e, interp) - sample(p - e, interp));
    }
    return g;
  }
  // Sobel: weight of neighbour (i, j, k) for the x derivative is i (2 - |j|) (2 - |k|); per side
  // the smoothing weights sum to 16 and the taps are 2 voxels apart, hence / 32.
  Vec3 g(0.0);
  for (int k = -1; k <= 1; ++k)
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) {
        if (i == 0 && j == 0 && k == 0) continue;
        const double v = sample(p + Vec3(i, j, k), interp);
        const Vec3 w(double((2 - std::abs(j)) * (2 - std::abs(k))), double((2 - std::abs(i)) * (2 - std::abs(k))),
                     double((2 - std::abs(i)) * (2 - std::abs(j))));
        g += Vec3(i, j, k) * w * v;
      }
  return g / 32.0;
}

ClassifiedGrid ClassifiedGrid::classify(const ScalarGrid& grid, const TransferFunction& tf) {
  ClassifiedGrid c;
  c.dims_ = grid.dims();
  c.values_.resize(size_t(grid.dims().count()));
  for (int64_t i = 0; i < grid.dims().count(); ++i) {
    const std::array<double, 4> e = evaluateTransferFunction(tf, grid.at(i));
    c.values_[size_t(i)] = {e[3] * e[0], e[3] * e[1], e[3] * e[2], e[3]};
  }
  return c;
}

std::array<double, 4> ClassifiedGrid::sample(const Vec3& p, Interpolation interp) const {
  if (interp == Interpolation::Nearest) {
    const int64_t i = nearestIndex(p.x, dims_.x), j = nearestIndex(p.y, dims_.y), k = nearestIndex(p.z, dims_.z);
    return values_[size_t(i + dims_.x * (j + dims_.y * k))];
  }
  const TrilinearTaps t = trilinearTaps(dims_, p);
  std::array<double, 4> out{};
  for (size_t c = 0; c < 8; ++c) {
    const std::array<double, 4>& v = values_[size_t(t.index[c])];
    for (size_t ch = 0; ch < 4; ++ch) out[ch] += t.weight[c] * v[ch];
  }
  return out;
}

}  // namespace af::render::reference

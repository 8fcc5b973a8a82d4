// Sampling of the CPU reference renderer in double (render/volume/render_settings.h, "Values"):
// the volume's physical values copied once into a dense grid, read by nearest, trilinear or
// uniform cubic B-spline interpolation with clamp-to-edge addressing (voxel indices clamped to
// [0, n-1]), and the gradients of that interpolated field in voxel units. The pre-classified
// field (tau rgb, tau) is a second grid read the same way (nearest or trilinear only).
//
// Why a copy instead of Volume::storedAt per tap: the reference marches billions of samples in
// the benchmarks, and the per-tap switch over the voxel type and rescale dominates. The copy
// holds slope * stored + intercept exactly (double), so trilinear reads agree with
// core/sampling.h sampleTrilinear to rounding (test_reference_sampling checks it).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/volume.h"
#include "render/transfer_function.h"
#include "render/volume/render_settings.h"

namespace af::render::reference {

// The eight taps and weights of a trilinear read at voxel coordinate p (clamp-to-edge), shared
// by the scalar and the classified grid so both interpolate identically.
struct TrilinearTaps {
  std::array<int64_t, 8> index;
  std::array<double, 8> weight;
};
// Inline: it is the inner loop of every linear march.
inline TrilinearTaps trilinearTaps(const Dims3& d, const Vec3& voxel) {
  // Per axis the lower tap and the upper tap's weight; clamping the coordinate to [0, n-1] first
  // is clamp-to-edge on indices (beyond the outer centres both taps are the edge voxel).
  int64_t lo[3], hi[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const int64_t n = d[a];
    const double c = std::clamp(voxel[a], 0.0, double(n - 1));
    const double fl = std::floor(c);
    lo[a] = int64_t(fl);
    hi[a] = std::min<int64_t>(lo[a] + 1, n - 1);
    f[a] = c - fl;
  }
  const int64_t sy = d.x, sz = d.x * d.y;
  const int64_t xs[2] = {lo[0], hi[0]}, ys[2] = {lo[1] * sy, hi[1] * sy}, zs[2] = {lo[2] * sz, hi[2] * sz};
  const double wx[2] = {1.0 - f[0], f[0]}, wy[2] = {1.0 - f[1], f[1]}, wz[2] = {1.0 - f[2], f[2]};
  TrilinearTaps t;
  for (int c = 0; c < 8; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, e = c >> 2;
    t.index[size_t(c)] = xs[a] + ys[b] + zs[e];
    t.weight[size_t(c)] = wx[a] * wy[b] * wz[e];
  }
  return t;
}

class ScalarGrid {
 public:
  static ScalarGrid fromVolume(const Volume& volume);
  const Dims3& dims() const { return dims_; }
  double at(int64_t linearIndex) const { return values_[size_t(linearIndex)]; }

  double nearest(const Vec3& voxel) const;
  double linear(const Vec3& voxel) const {
    const TrilinearTaps t = trilinearTaps(dims_, voxel);
    double v = 0.0;
    for (size_t c = 0; c < 8; ++c) v += t.weight[c] * values_[size_t(t.index[c])];
    return v;
  }
  double cubic(const Vec3& voxel) const;
  double sample(const Vec3& voxel, Interpolation interpolation) const {
    switch (interpolation) {
      case Interpolation::Nearest: return nearest(voxel);
      case Interpolation::Cubic: return cubic(voxel);
      case Interpolation::Linear: break;
    }
    return linear(voxel);
  }
  // d value / d voxel of the interpolated field: central differences at +-1 voxel, or the
  // 3 x 3 x 3 Sobel operator (derivative (-1, 0, 1), smoothing (1, 2, 1) x (1, 2, 1), / 32 so
  // that a linear field's gradient is exact).
  Vec3 gradientVoxel(const Vec3& voxel, Interpolation interpolation, GradientOperator op) const;

 private:
  Dims3 dims_;
  std::vector<double> values_;
};

// Pre-classification: every voxel classified by the exact transfer function as (tau r, tau g,
// tau b, tau), then interpolated, so transparent neighbours do not bleed colour.
class ClassifiedGrid {
 public:
  static ClassifiedGrid classify(const ScalarGrid& grid, const TransferFunction& tf);
  // Nearest or trilinear (cubic is refused for pre-classification before it gets here).
  std::array<double, 4> sample(const Vec3& voxel, Interpolation interpolation) const;

 private:
  Dims3 dims_;
  std::vector<std::array<double, 4>> values_;
};

// Index of floor(p + 1/2) on one axis, clamped to [0, n-1].
int64_t nearestIndex(double p, int64_t n);

}  // namespace af::render::reference

#include "core/sampling.h"

#include <algorithm>
#include <limits>

namespace af {

double sampleTrilinear(const Volume& volume, const Vec3& voxel) {
  const Dims3& d = volume.dims();
  const double n[3] = {double(d.x), double(d.y), double(d.z)};
  int64_t i0[3], i1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    // Clamp-to-edge on texel coordinates: positions beyond the outer voxel centres take the
    // edge value, as the sampler does.
    const double c = std::clamp(voxel[a], 0.0, n[a] - 1.0);
    const double fl = std::floor(c);
    i0[a] = int64_t(fl);
    i1[a] = std::min<int64_t>(i0[a] + 1, d[a] - 1);
    f[a] = c - fl;
  }
  auto v = [&](int64_t x, int64_t y, int64_t z) { return volume.storedAt(volume.index(x, y, z)); };
  const double c00 = v(i0[0], i0[1], i0[2]) * (1 - f[0]) + v(i1[0], i0[1], i0[2]) * f[0];
  const double c10 = v(i0[0], i1[1], i0[2]) * (1 - f[0]) + v(i1[0], i1[1], i0[2]) * f[0];
  const double c01 = v(i0[0], i0[1], i1[2]) * (1 - f[0]) + v(i1[0], i0[1], i1[2]) * f[0];
  const double c11 = v(i0[0], i1[1], i1[2]) * (1 - f[0]) + v(i1[0], i1[1], i1[2]) * f[0];
  const double c0 = c00 * (1 - f[1]) + c10 * f[1];
  const double c1 = c01 * (1 - f[1]) + c11 * f[1];
  const double stored = c0 * (1 - f[2]) + c1 * f[2];
  return volume.rescaleSlope() * stored + volume.rescaleIntercept();
}

bool insideGrid(const Dims3& d, const Vec3& p) {
  return p.x >= -0.5 && p.y >= -0.5 && p.z >= -0.5 && p.x <= double(d.x) - 0.5 &&
         p.y <= double(d.y) - 0.5 && p.z <= double(d.z) - 0.5;
}

bool intersectBox(const Vec3& o, const Vec3& dir, const Vec3& lo, const Vec3& hi, double& tEnter,
                  double& tExit) {
  tEnter = -std::numeric_limits<double>::infinity();
  tExit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double t0 = (lo[a] - o[a]) / dir[a], t1 = (hi[a] - o[a]) / dir[a];
    if (t0 > t1) std::swap(t0, t1);
    tEnter = std::max(tEnter, t0);
    tExit = std::min(tExit, t1);
  }
  return tEnter <= tExit;
}

}  // namespace af

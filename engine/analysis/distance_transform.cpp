#include "analysis/distance_transform.h"

#include <cmath>
#include <deque>
#include <limits>

namespace af::analysis {

std::vector<float> distanceToBackgroundMm(const std::vector<int64_t>& voxels, const std::vector<int32_t>& local,
                                          const Dims3& d, const Vec3& sp) {
  const size_t m = voxels.size();
  std::vector<float> out(m, 0.0f);
  std::vector<int64_t> site(m, -1);
  std::vector<double> best(m, std::numeric_limits<double>::infinity());
  std::vector<uint8_t> queued(m, 0);
  auto coords = [&](int64_t v, int64_t& x, int64_t& y, int64_t& z) {
    x = v % d.x, y = v / d.x % d.y, z = v / (d.x * d.y);
  };
  auto dist2 = [&](int64_t a, int64_t b) {
    int64_t ax, ay, az, bx, by, bz;
    coords(a, ax, ay, az);
    coords(b, bx, by, bz);
    const double dx = double(ax - bx) * sp.x, dy = double(ay - by) * sp.y, dz = double(az - bz) * sp.z;
    return dx * dx + dy * dy + dz * dz;
  };
  auto forNeighbours = [&](int64_t v, const auto& visit) {
    int64_t x, y, z;
    coords(v, x, y, z);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int64_t nx = x + dx, ny = y + dy, nz = z + dz;
          if ((!dx && !dy && !dz) || nx < 0 || ny < 0 || nz < 0 || nx >= d.x || ny >= d.y || nz >= d.z) continue;
          visit(nx + d.x * (ny + d.y * nz));
        }
  };
  std::deque<int32_t> queue;
  // Seeds: mask voxels with an outside neighbour take the nearest one.
  for (size_t i = 0; i < m; ++i) {
    forNeighbours(voxels[i], [&](int64_t nv) {
      if (local[size_t(nv)] >= 0) return;
      const double d2 = dist2(voxels[i], nv);
      if (d2 < best[i]) best[i] = d2, site[i] = nv;
    });
    if (site[i] >= 0) queue.push_back(int32_t(i)), queued[i] = 1;
  }
  while (!queue.empty()) {
    const int32_t i = queue.front();
    queue.pop_front();
    queued[size_t(i)] = 0;
    const int64_t s = site[size_t(i)];
    forNeighbours(voxels[size_t(i)], [&](int64_t nv) {
      const int32_t j = local[size_t(nv)];
      if (j < 0) return;
      const double d2 = dist2(nv, s);
      if (d2 < best[size_t(j)]) {
        best[size_t(j)] = d2;
        site[size_t(j)] = s;
        if (!queued[size_t(j)]) queue.push_back(j), queued[size_t(j)] = 1;
      }
    });
  }
  for (size_t i = 0; i < m; ++i)
    out[i] = std::isfinite(best[i]) ? float(std::sqrt(best[i])) : std::numeric_limits<float>::infinity();
  return out;
}

}  // namespace af::analysis

#include "analysis/distance_transform.h"

#include <cmath>
#include <deque>
#include <limits>

namespace af::analysis {

std::vector<float> distanceToBackgroundMm(const std::vector<int64_t>& voxels, const std::vector<int32_t>& local,
                                          const Dims3& d, const Vec3& sp) {
  const size_t m = voxels.size();
  std::vector<float> out(m, 0.0f);
  // Per mask voxel: its coordinates, its nearest outside site's coordinates and squared distance.
  struct Xyz {
    int32_t x, y, z;
  };
  std::vector<Xyz> at(m), site(m, Xyz{0, 0, 0});
  for (size_t i = 0; i < m; ++i) {
    const int64_t v = voxels[i];
    at[i] = {int32_t(v % d.x), int32_t(v / d.x % d.y), int32_t(v / (d.x * d.y))};
  }
  std::vector<double> best(m, std::numeric_limits<double>::infinity());
  std::vector<uint8_t> queued(m, 0);
  auto dist2 = [&](const Xyz& a, const Xyz& b) {
    const double dx = double(a.x - b.x) * sp.x, dy = double(a.y - b.y) * sp.y, dz = double(a.z - b.z) * sp.z;
    return dx * dx + dy * dy + dz * dz;
  };
  int64_t offsets[26];
  Xyz steps[26];
  int nOffsets = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) {
          offsets[nOffsets] = dx + d.x * (dy + d.y * dz);
          steps[nOffsets++] = {dx, dy, dz};
        }
  std::deque<int32_t> queue;
  // Seeds: mask voxels with an outside neighbour (index -1; -2 marks beyond the grid, which is
  // not outside) take the nearest one. The caller pads the grid, so neighbours always exist.
  for (size_t i = 0; i < m; ++i) {
    for (int n = 0; n < 26; ++n) {
      if (local[size_t(voxels[i] + offsets[n])] != -1) continue;
      const Xyz q{at[i].x + steps[n].x, at[i].y + steps[n].y, at[i].z + steps[n].z};
      const double d2 = dist2(at[i], q);
      if (d2 < best[i]) best[i] = d2, site[i] = q;
    }
    if (std::isfinite(best[i])) queue.push_back(int32_t(i)), queued[i] = 1;
  }
  while (!queue.empty()) {
    const int32_t i = queue.front();
    queue.pop_front();
    queued[size_t(i)] = 0;
    const Xyz s = site[size_t(i)];
    for (int n = 0; n < 26; ++n) {
      const int32_t j = local[size_t(voxels[size_t(i)] + offsets[n])];
      if (j < 0) continue;
      const double d2 = dist2(at[size_t(j)], s);
      if (d2 < best[size_t(j)]) {
        best[size_t(j)] = d2;
        site[size_t(j)] = s;
        if (!queued[size_t(j)]) queue.push_back(j), queued[size_t(j)] = 1;
      }
    }
  }
  for (size_t i = 0; i < m; ++i)
    out[i] = std::isfinite(best[i]) ? float(std::sqrt(best[i])) : std::numeric_limits<float>::infinity();
  return out;
}

}  // namespace af::analysis

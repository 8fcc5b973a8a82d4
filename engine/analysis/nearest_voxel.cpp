#include "analysis/nearest_voxel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace af::analysis {

NearestVoxel::NearestVoxel(const Vec3& spacingMm)
    : spacing_(spacingMm), minSpacing_(std::min({spacingMm.x, spacingMm.y, spacingMm.z})) {}

void NearestVoxel::add(int32_t id, int64_t x, int64_t y, int64_t z) {
  const int64_t c[3] = {cellOf(x), cellOf(y), cellOf(z)};
  const bool first = hi_[0] < lo_[0];
  for (int a = 0; a < 3; ++a) {
    lo_[a] = first ? c[a] : std::min(lo_[a], c[a]);
    hi_[a] = first ? c[a] : std::max(hi_[a], c[a]);
  }
  cells_[key(c[0], c[1], c[2])].push_back({id, x, y, z});
}

NearestVoxel::Hit NearestVoxel::nearest(int64_t x, int64_t y, int64_t z) const {
  Hit best;
  if (hi_[0] < lo_[0]) return best;
  best.distanceMm = std::numeric_limits<double>::infinity();
  const int64_t c[3] = {cellOf(x), cellOf(y), cellOf(z)};
  int64_t maxRing = 0;
  for (int a = 0; a < 3; ++a) maxRing = std::max({maxRing, c[a] - lo_[a], hi_[a] - c[a]});
  for (int64_t r = 0; r <= maxRing; ++r) {
    // A voxel in shell r or beyond is at least (r - 1) cells and a voxel away along some axis.
    if (best.id >= 0 && best.distanceMm <= double((r - 1) * kCell + 1) * minSpacing_) break;
    for (int64_t dz = -r; dz <= r; ++dz)
      for (int64_t dy = -r; dy <= r; ++dy)
        for (int64_t dx = -r; dx <= r; ++dx) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
          const auto it = cells_.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells_.end()) continue;
          for (const Entry& e : it->second) {
            const double d = glm::length(Vec3(double(e.x - x), double(e.y - y), double(e.z - z)) * spacing_);
            if (d < best.distanceMm || (d == best.distanceMm && e.id < best.id)) best = {e.id, e.x, e.y, e.z, d};
          }
        }
  }
  return best;
}

}  // namespace af::analysis

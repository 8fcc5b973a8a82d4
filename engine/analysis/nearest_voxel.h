// The nearest of a growing set of voxels to a query voxel, in mm on an anisotropic grid: the
// centreline's rescue pass (centreline.h) asks it, for a few thousand candidate voxels, which
// skeleton voxel they lie beside. Voxels are bucketed in cubes of kCell^3; a query searches
// shells of cubes outwards until no farther shell can hold a nearer voxel. Ties go to the
// smaller id, so the answer does not depend on the order voxels were added in.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/math.h"

namespace af::analysis {

class NearestVoxel {
 public:
  explicit NearestVoxel(const Vec3& spacingMm);

  void add(int32_t id, int64_t x, int64_t y, int64_t z);

  struct Hit {
    int32_t id = -1;  // -1: the set is empty
    int64_t x = 0, y = 0, z = 0;
    double distanceMm = 0.0;
  };
  Hit nearest(int64_t x, int64_t y, int64_t z) const;

 private:
  static constexpr int64_t kCell = 8;
  struct Entry {
    int32_t id;
    int64_t x, y, z;
  };
  static int64_t cellOf(int64_t v) { return v >= 0 ? v / kCell : -((-v + kCell - 1) / kCell); }
  static int64_t key(int64_t cx, int64_t cy, int64_t cz) { return (cx + (1 << 20)) + ((cy + (1 << 20)) << 21) + ((cz + (1 << 20)) << 42); }

  Vec3 spacing_;
  double minSpacing_;
  std::unordered_map<int64_t, std::vector<Entry>> cells_;
  int64_t lo_[3] = {0, 0, 0}, hi_[3] = {-1, -1, -1};  // occupied cell range
};

}  // namespace af::analysis

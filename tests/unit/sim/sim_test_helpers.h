// Small helpers shared by the phantom tests.
#pragma once

#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "sim/phantom.h"

namespace af::sim::test {

inline Phantom makePhantom(const PhantomOptions& options) {
  auto result = generatePhantom(options);
  if (!result.ok()) FAIL("generatePhantom: " << result.error().message);
  return std::move(result).value();
}

inline PhantomOptions cleanOptions(PhantomKind kind, int size) {
  PhantomOptions o;
  o.kind = kind;
  o.size = size;
  o.withNoise = false;
  return o;
}

// Nearest voxel index of a world point, or false when it falls outside the grid.
inline bool nearestVoxel(const Volume& v, const Vec3& worldMm, std::array<int64_t, 3>& ijk) {
  const Vec3 c = transformPoint(v.voxelFromWorld(), worldMm);
  for (int a = 0; a < 3; ++a) {
    ijk[a] = int64_t(std::llround(c[a]));
    if (ijk[a] < 0 || ijk[a] >= v.dims()[a]) return false;
  }
  return true;
}

inline double valueNearest(const Volume& v, const Vec3& worldMm) {
  std::array<int64_t, 3> ijk{};
  if (!nearestVoxel(v, worldMm, ijk)) return std::nan("");
  return v.valueAt(ijk[0], ijk[1], ijk[2]);
}

inline Vec3 voxelCenterWorld(const Volume& v, int64_t i, int64_t j, int64_t k) {
  return transformPoint(v.worldFromVoxel(), Vec3{double(i), double(j), double(k)});
}

}  // namespace af::sim::test

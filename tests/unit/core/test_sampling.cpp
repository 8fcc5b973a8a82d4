#include <catch2/catch.hpp>

#include "core/sampling.h"

using namespace af;

TEST_CASE("trilinear sampling reproduces a linear field exactly inside the grid", "[core][sampling]") {
  auto v = Volume::create({5, 4, 3}, VoxelType::Float32, Mat4(1.0)).value();
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) v.setStored(v.index(i, j, k), 2.0 * i - 3.0 * j + 5.0 * k);
  CHECK(sampleTrilinear(v, {1.25, 2.5, 0.75}) == Approx(2.5 - 7.5 + 3.75));
  // Clamp to edge outside the voxel centres.
  CHECK(sampleTrilinear(v, {-0.4, 0, 0}) == Approx(0.0));
  CHECK(sampleTrilinear(v, {4.4, 3, 2}) == Approx(8 - 9 + 10));
}

TEST_CASE("ray-box intersection", "[core][sampling]") {
  double t0, t1;
  REQUIRE(intersectBox({-5, 0.5, 0.5}, {1, 0, 0}, {0, 0, 0}, {1, 1, 1}, t0, t1));
  CHECK(t0 == Approx(5));
  CHECK(t1 == Approx(6));
  CHECK_FALSE(intersectBox({-5, 2, 0.5}, {1, 0, 0}, {0, 0, 0}, {1, 1, 1}, t0, t1));
  CHECK(insideGrid({2, 2, 2}, {-0.5, 1.5, 0}));
  CHECK_FALSE(insideGrid({2, 2, 2}, {-0.51, 0, 0}));
}

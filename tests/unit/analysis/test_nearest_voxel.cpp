// The nearest-voxel index of the centreline's rescue pass against a brute-force search.
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <vector>

#include "analysis/nearest_voxel.h"

using namespace af;

TEST_CASE("the nearest-voxel index finds the brute-force nearest voxel, ties to the smaller id", "[analysis][centrelines]") {
  const Vec3 spacing(0.55, 0.55, 1.0);
  analysis::NearestVoxel index(spacing);
  CHECK(index.nearest(3, 4, 5).id == -1);
  struct P {
    int64_t x, y, z;
  };
  std::vector<P> points;
  uint64_t state = 12345;
  auto next = [&](int64_t range) {  // a fixed LCG: the same points on every run
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return int64_t((state >> 33) % uint64_t(range));
  };
  // Clusters and strays, some at negative coordinates, so that shells of several cells are searched.
  for (int i = 0; i < 400; ++i) points.push_back({next(60) - 10, next(60) - 10, next(30) - 5});
  for (int i = 0; i < 10; ++i) points.push_back({100 + next(5), -40 + next(5), 50 + next(5)});
  points.push_back(points[7]);  // a duplicate: the smaller id wins the tie
  for (size_t i = 0; i < points.size(); ++i) index.add(int32_t(i), points[i].x, points[i].y, points[i].z);
  for (int q = 0; q < 300; ++q) {
    const int64_t x = next(160) - 40, y = next(120) - 60, z = next(80) - 15;
    double best = std::numeric_limits<double>::infinity();
    int32_t bestId = -1;
    for (size_t i = 0; i < points.size(); ++i) {
      const double d = glm::length(Vec3(double(points[i].x - x), double(points[i].y - y), double(points[i].z - z)) * spacing);
      if (d < best) best = d, bestId = int32_t(i);
    }
    const analysis::NearestVoxel::Hit h = index.nearest(x, y, z);
    INFO("query " << x << " " << y << " " << z);
    CHECK(h.id == bestId);
    CHECK(h.distanceMm == Approx(best).epsilon(1e-12));
  }
  const analysis::NearestVoxel::Hit dup = index.nearest(points[7].x, points[7].y, points[7].z);
  CHECK(dup.id == 7);
  CHECK(dup.distanceMm == 0.0);
}

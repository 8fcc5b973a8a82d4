// The 2x pyramid keeps world placement and averages values.
#include <catch2/catch.hpp>

#include "registration/pyramid.h"

using namespace af;
using namespace af::registration;

TEST_CASE("Downsampling averages 2x2x2 blocks and keeps every block centre in place", "[registration]") {
  const Mat4 worldFromVoxel = glm::translate(Mat4(1.0), Vec3(-10, 5, 3)) * rotationZ(0.3) *
                              glm::scale(Mat4(1.0), Vec3(0.8, 0.9, 1.5));
  auto v = Volume::create({7, 6, 4}, VoxelType::Float32, worldFromVoxel);
  REQUIRE(v.ok());
  for (int64_t k = 0; k < 4; ++k)
    for (int64_t j = 0; j < 6; ++j)
      for (int64_t i = 0; i < 7; ++i) v->data<float>()[v->index(i, j, k)] = float(i + 10 * j + 100 * k);
  auto d = downsampleByTwo(*v);
  REQUIRE(d.ok());
  CHECK(d->dims() == Dims3{4, 3, 2});
  // Block (1, 1, 1) covers voxels 2..3, 2..3, 2..3: mean value 2.5 + 25 + 250.
  CHECK(d->valueAt(1, 1, 1) == Approx(277.5));
  // The last x block of an odd axis holds one voxel column (i = 6).
  CHECK(d->valueAt(3, 0, 0) == Approx(6 + 5 + 50));
  const Vec3 coarse = transformPoint(d->worldFromVoxel(), Vec3(1, 1, 1));
  const Vec3 fine = transformPoint(v->worldFromVoxel(), Vec3(2.5, 2.5, 2.5));
  CHECK(glm::length(coarse - fine) < 1e-9);
}

TEST_CASE("Integer volumes stay integer and in range through the pyramid", "[registration]") {
  auto v = Volume::create({16, 16, 16}, VoxelType::Int16, Volume::axisAlignedWorldFromVoxel(Vec3(1.0), Vec3(0.0)),
                          1.0, -1024.0);
  REQUIRE(v.ok());
  for (int64_t i = 0; i < v->voxelCount(); ++i) v->setStored(i, double((i * 37) % 3000));
  auto p = buildPyramid(*v, 3);
  REQUIRE(p.ok());
  REQUIRE(p->size() == 3);
  CHECK((*p)[2].dims() == Dims3{4, 4, 4});
  CHECK((*p)[2].type() == VoxelType::Int16);
  CHECK((*p)[2].rescaleIntercept() == -1024.0);
  const ValueRange full = v->valueRange(), coarse = (*p)[2].valueRange();
  CHECK(coarse.min >= full.min);
  CHECK(coarse.max <= full.max);
}

TEST_CASE("Automatic level count keeps the coarsest grid at 24 voxels or more", "[registration]") {
  CHECK(automaticLevelCount({256, 256, 256}, {256, 256, 198}) == 4);
  CHECK(automaticLevelCount({96, 96, 96}, {96, 96, 74}) == 2);
  CHECK(automaticLevelCount({124, 160, 140}, {124, 160, 140}) == 3);
  CHECK(automaticLevelCount({20, 20, 20}, {64, 64, 64}) == 1);
}

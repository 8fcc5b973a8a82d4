#include <catch2/catch.hpp>

#include "core/volume.h"

using namespace af;

TEST_CASE("validateDims rejects zero, negative, oversized and overflowing dims", "[core][volume]") {
  CHECK(validateDims({64, 64, 64}, "t").ok());
  CHECK_FALSE(validateDims({0, 64, 64}, "t").ok());
  CHECK_FALSE(validateDims({64, -1, 64}, "t").ok());
  CHECK_FALSE(validateDims({65536, 1, 1}, "t").ok());
  // 65535^3 is about 2.8e14 voxels: each axis is legal, the product is not.
  const Status s = validateDims({65535, 65535, 65535}, "t");
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.find("limit") != std::string::npos);
  // 2^31 voxels exactly is allowed; one more axis step is not.
  CHECK(validateDims({2048, 1024, 1024}, "t").ok());
  CHECK_FALSE(validateDims({2049, 1024, 1024}, "t").ok());
}

TEST_CASE("validateWorldFromVoxel rejects NaN, zero spacing and singular axes", "[core][volume]") {
  Mat4 m = Volume::axisAlignedWorldFromVoxel({1, 1, 1}, {0, 0, 0});
  CHECK(validateWorldFromVoxel(m, "t").ok());
  Mat4 nan = m;
  nan[0][0] = std::nan("");
  CHECK_FALSE(validateWorldFromVoxel(nan, "t").ok());
  Mat4 zero = m;
  zero[1][1] = 0.0;
  CHECK_FALSE(validateWorldFromVoxel(zero, "t").ok());
  Mat4 singular = m;
  singular[2] = Vec4(1, 0, 0, 0);  // z axis parallel to x
  CHECK_FALSE(validateWorldFromVoxel(singular, "t").ok());
}

TEST_CASE("Volume stores native values and applies rescale", "[core][volume]") {
  auto r = Volume::create({4, 3, 2}, VoxelType::Int16, Volume::axisAlignedWorldFromVoxel({0.5, 1, 2}, {10, 20, 30}), 2.0, -100.0);
  REQUIRE(r.ok());
  Volume v = std::move(r).value();
  CHECK(v.bytes().size() == 4 * 3 * 2 * 2);
  v.setStored(v.index(1, 2, 1), 300.0);
  v.setStored(v.index(0, 0, 0), -40000.0);  // clamps to int16 range
  CHECK(v.storedAt(v.index(1, 2, 1)) == 300.0);
  CHECK(v.valueAt(1, 2, 1) == 500.0);
  CHECK(v.storedAt(0) == -32768.0);
  CHECK(v.spacingMm() == Vec3(0.5, 1, 2));
  CHECK(v.centerWorld() == Vec3(10 + 0.5 * 1.5, 20 + 1.0, 30 + 1.0));
  Vec3 lo, hi;
  v.worldBounds(lo, hi);
  CHECK(lo == Vec3(9.75, 19.5, 29.0));
  CHECK(hi == Vec3(11.75, 22.5, 33.0));
  const ValueRange range = v.valueRange();
  CHECK(range.min == 2.0 * -32768 - 100.0);
  CHECK(range.max == 500.0);
}

TEST_CASE("Volume::create rejects a non-finite or zero rescale", "[core][volume]") {
  const Mat4 m = Volume::axisAlignedWorldFromVoxel({1, 1, 1}, {0, 0, 0});
  CHECK_FALSE(Volume::create({2, 2, 2}, VoxelType::UInt8, m, std::nan(""), 0).ok());
  CHECK_FALSE(Volume::create({2, 2, 2}, VoxelType::UInt8, m, 1.0, INFINITY).ok());
  CHECK_FALSE(Volume::create({2, 2, 2}, VoxelType::UInt8, m, 0.0, 0.0).ok());
}

TEST_CASE("float volumes report NaN voxels and ignore them in the range", "[core][volume]") {
  auto v = Volume::create({2, 1, 1}, VoxelType::Float32, Mat4(1.0)).value();
  v.setStored(0, 5.0);
  v.data<float>()[1] = std::nanf("");
  CHECK(v.hasNonFinite());
  CHECK(v.valueRange().min == 5.0);
  CHECK(v.valueRange().max == 5.0);
}

TEST_CASE("voxel type names round trip", "[core][volume]") {
  for (VoxelType t : {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32})
    CHECK(voxelTypeFromName(voxelTypeName(t)).value() == t);
  CHECK_FALSE(voxelTypeFromName("complex64").ok());
}

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "io/volume_reader.h"
#include "support/test_paths.h"
#include "unit/io/dicom_synth.h"

using namespace af;

namespace {

Volume smallVolume() {
  auto v = Volume::create(Dims3{4, 3, 2}, VoxelType::Int16,
                          Volume::axisAlignedWorldFromVoxel(Vec3(0.5, 1.0, 2.0), Vec3(-1.0, -2.0, -3.0)), 2.0, 10.0);
  REQUIRE(v.ok());
  for (int64_t i = 0; i < v->voxelCount(); ++i) v->setStored(i, double(i) - 5.0);
  return std::move(v).value();
}

}  // namespace

TEST_CASE("readVolume and writeVolume dispatch on the extension", "[io][volume]") {
  const std::string dir = test::makeTempDir("dispatch");
  const Volume original = smallVolume();
  for (const char* name : {"a.nii", "b.nii.gz", "c.raw", "d.json", "E.NII.GZ"}) {
    const std::string path = dir + "/" + name;
    REQUIRE(io::writeVolume(original, path).ok());
    auto back = io::readVolume(path);
    INFO(path << ": " << (back.ok() ? "" : back.error().message));
    REQUIRE(back.ok());
    CHECK(back->bytes() == original.bytes());
    CHECK(back->worldFromVoxel() == original.worldFromVoxel());
  }
  auto bad = io::writeVolume(original, dir + "/x.png");
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error().message, Catch::Contains("x.png") && Catch::Contains("unknown volume format"));
  auto missing = io::readVolume(dir + "/nothing.nii");
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.error().message, Catch::Contains("nothing.nii") && Catch::Contains("no such file"));
  CHECK_FALSE(io::readVolume("").ok());
}

TEST_CASE("readVolume reads a folder as a DICOM series and a .dcm as its own series only", "[io][volume]") {
  const std::string dir = test::makeTempDir("dispatch-dicom");
  test::SynthSlice a, b;
  b.seriesUid = "1.2.3.99";
  REQUIRE(test::writeSynthSeries(dir, 3, 2.0, a).ok());
  for (int k = 0; k < 2; ++k) {
    b.instanceNumber = k + 1;
    b.positionLps = Vec3(0, 0, 5.0 * k);
    REQUIRE(test::writeSynthSlice(b, dir + "/other" + std::to_string(k) + ".dcm").ok());
  }
  CHECK_FALSE(io::readVolume(dir).ok());  // two series: the folder alone is ambiguous
  auto own = io::readVolume(dir + "/other1.dcm");
  INFO((own.ok() ? "" : own.error().message));
  REQUIRE(own.ok());
  CHECK(own->dims().z == 2);
  CHECK(own->spacingMm().z == Approx(5.0));
}

TEST_CASE("volumeInfoJson reports geometry, type, scaling and physical range", "[io][volume]") {
  const Volume v = smallVolume();
  const nlohmann::json j = io::volumeInfoJson(v);
  CHECK(j["dims"] == nlohmann::json({4, 3, 2}));
  CHECK(j["spacing_mm"] == nlohmann::json({0.5, 1.0, 2.0}));
  CHECK(j["voxel_type"] == "int16");
  CHECK(j["rescale_slope"] == 2.0);
  CHECK(j["rescale_intercept"] == 10.0);
  CHECK(j["world_from_voxel"][0] == nlohmann::json({0.5, 0.0, 0.0, -1.0}));
  CHECK(j["world_from_voxel"][3] == nlohmann::json({0.0, 0.0, 0.0, 1.0}));
  CHECK(j["world_bounds_mm"]["min"] == nlohmann::json({-1.25, -2.5, -4.0}));
  CHECK(j["world_bounds_mm"]["max"] == nlohmann::json({0.75, 0.5, 0.0}));
  CHECK(j["value_range"]["min"] == 2.0 * -5.0 + 10.0);
  CHECK(j["value_range"]["max"] == 2.0 * 18.0 + 10.0);
}

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "io/raw_volume.h"
#include "io/volume_reader.h"
#include "support/test_paths.h"

using namespace af;
using nlohmann::json;

namespace {

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

Volume ramp(VoxelType type, const Mat4& m) {
  auto v = Volume::create(Dims3{3, 4, 2}, type, m, 2.0, -5.0);
  REQUIRE(v.ok());
  for (int64_t i = 0; i < v->voxelCount(); ++i) v->setStored(i, double(i * 11 % 200));
  return std::move(v).value();
}

}  // namespace

TEST_CASE("raw volume round trip for each voxel type, axis-aligned and oblique", "[io][raw]") {
  const std::string dir = test::makeTempDir("raw-rt");
  const Mat4 aligned = Volume::axisAlignedWorldFromVoxel(Vec3(0.5, 0.7, 1.9), Vec3(-1.1, 2.2, 3.3));
  const Mat4 oblique = rigidFromRotationVector(Vec3(0.1, -0.2, 0.3), Vec3(5, 6, 7)) *
                       Volume::axisAlignedWorldFromVoxel(Vec3(0.9, 0.8, 1.7), Vec3(0.0));
  for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32}) {
    for (const Mat4* m : {&aligned, &oblique}) {
      const Volume original = ramp(type, *m);
      const std::string path = dir + "/v_" + voxelTypeName(type) + (m == &aligned ? "_a" : "_o") + ".raw";
      REQUIRE(io::writeRawVolume(original, path).ok());
      for (const std::string& readPath : {path, io::rawSidecarPathFor(path)}) {
        auto back = io::readRawVolume(readPath);
        INFO(readPath << ": " << (back.ok() ? "" : back.error().message));
        REQUIRE(back.ok());
        CHECK(back->bytes() == original.bytes());
        CHECK(back->type() == type);
        CHECK(back->worldFromVoxel() == original.worldFromVoxel());  // JSON keeps doubles exactly
        CHECK(back->rescaleSlope() == 2.0);
        CHECK(back->rescaleIntercept() == -5.0);
      }
    }
  }
}

TEST_CASE("raw sidecar honours byte_order, header_bytes and origin", "[io][raw]") {
  const std::string dir = test::makeTempDir("raw-fields");
  writeBytes(dir + "/be.raw", {0xAA, 0xBB, 0xCC, 0x01, 0x02, 0xFF, 0xFE});  // 3-byte header, 2 uint16
  writeText(dir + "/be.json", R"({"file": "be.raw", "dims": [2, 1, 1], "voxel_type": "uint16",
    "spacing_mm": [0.5, 1, 2], "origin_mm": [1, 2, 3], "byte_order": "big", "header_bytes": 3,
    "description": "hand-made"})");
  auto v = io::readRawVolume(dir + "/be.raw");
  INFO((v.ok() ? "" : v.error().message));
  REQUIRE(v.ok());
  CHECK(v->storedAt(0) == 0x0102);
  CHECK(v->storedAt(1) == 0xFFFE);
  CHECK(v->worldFromVoxel() == Volume::axisAlignedWorldFromVoxel(Vec3(0.5, 1, 2), Vec3(1, 2, 3)));
}

TEST_CASE("raw sidecar errors name the field and the sidecar", "[io][raw]") {
  const std::string dir = test::makeTempDir("raw-errors");
  writeBytes(dir + "/d.raw", std::vector<uint8_t>(8, 0));
  const json base = {{"file", "d.raw"}, {"dims", {2, 2, 2}}, {"voxel_type", "uint8"}, {"spacing_mm", {1, 1, 1}}};
  struct Case {
    const char* name;
    json change;  // merged into base; null values remove the key
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"no_dims", {{"dims", nullptr}}, "\"dims\" is missing"},
      {"dims_str", {{"dims", "2x2x2"}}, "\"dims\" must be an array of 3 integers"},
      {"dims_neg", {{"dims", {2, -2, 2}}}, "dims[1]: -2 is outside the valid range [1, 65535] voxels"},
      {"dims_big", {{"dims", {uint64_t(1) << 63, 1, 1}}}, "dims[0]: 9223372036854775808 is outside the valid range [1, 65535] voxels"},
      {"dims_mismatch", {{"dims", {2, 2, 3}}}, "has 8 bytes but header_bytes 0 + dims 2 x 2 x 3 x 1 bytes (uint8) need 12"},
      {"type", {{"voxel_type", "int64"}}, "unknown voxel type 'int64'"},
      {"spacing_nan", {{"spacing_mm", {1, "nan", 1}}}, "\"spacing_mm[1]\" must be a number, not string"},
      {"spacing_zero", {{"spacing_mm", {1, 1, 0}}}, "spacing_mm[2]: 0 is outside the valid range [1e-06, 1000000] mm"},
      {"order", {{"byte_order", "pdp"}}, "\"byte_order\" must be \"little\" or \"big\""},
      {"unknown", {{"spacingMm", {1, 1, 1}}}, "\"spacingMm\" is not a known sidecar field"},
      {"both", {{"world_from_voxel", json::array()}}, "cannot be combined"},
      {"header", {{"header_bytes", 1.5}}, "\"header_bytes\" must be a non-negative integer"},
      {"missing_raw", {{"file", "nope.raw"}}, "does not exist"},
  };
  for (const Case& c : cases) {
    json j = base;
    for (const auto& item : c.change.items()) {
      if (item.value().is_null()) j.erase(item.key());
      else j[item.key()] = item.value();
    }
    const std::string path = dir + "/" + c.name + ".json";
    writeText(path, j.dump());
    auto v = io::readRawVolume(path);
    INFO(c.name);
    REQUIRE_FALSE(v.ok());
    CHECK_THAT(v.error().message, Catch::Contains(c.expect) && Catch::Contains(path));
  }
  auto noSidecar = io::readRawVolume(dir + "/d.raw");
  REQUIRE_FALSE(noSidecar.ok());
  CHECK_THAT(noSidecar.error().message, Catch::Contains("d.json") && Catch::Contains("does not exist"));
}

TEST_CASE("raw writer rejects other extensions and leaves no partial files", "[io][raw]") {
  const std::string dir = test::makeTempDir("raw-write");
  const Volume v = ramp(VoxelType::UInt8, Mat4(1.0));
  CHECK_FALSE(io::writeRawVolume(v, dir + "/x.bin").ok());
  CHECK_FALSE(io::writeRawVolume(v, dir + "/no/such/folder/x.raw").ok());
  CHECK(std::filesystem::is_empty(dir));
}

TEST_CASE("a sidecar whose file name holds a NUL character is refused, not cut at the NUL", "[io][raw]") {
  const std::string dir = test::makeTempDir("raw-nul");
  std::ofstream(dir + "/v.raw", std::ios::binary) << std::string(64, '\0');
  nlohmann::json j = {{"file", std::string("v.raw\0.bak", 10)}, {"dims", {4, 4, 4}}, {"voxel_type", "uint8"},
                      {"spacing_mm", {1, 1, 1}}};
  std::ofstream(dir + "/v.json") << j.dump();
  const auto r = io::readVolume(dir + "/v.json");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("v.json") && Catch::Contains("\"v.raw\\u0000.bak\" holds a NUL character"));
}

// Calibration files: exact round trip, the shipped sample table, and a corpus of bad files that
// must be rejected with the file and the sample named.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "geometry/calibration_json.h"
#include "geometry/calibration_synthetic.h"
#include "support/test_paths.h"
#include "unit/io/alloc_probe.h"

using namespace af;
using namespace af::geometry;

namespace {

const std::string kDataDir = AF_GEOMETRY_TEST_DATA_DIR;
const std::string kSamplePath = std::string(AF_ASSETS_DIR) + "/calibration/sample_calibration.json";

bool sameTable(const CalibrationTable& a, const CalibrationTable& b) {
  if (a.primaryGrid().count != b.primaryGrid().count || a.secondaryGrid().count != b.secondaryGrid().count ||
      a.primaryGrid().startDeg != b.primaryGrid().startDeg || a.primaryGrid().stepDeg != b.primaryGrid().stepDeg ||
      a.secondaryGrid().startDeg != b.secondaryGrid().startDeg || a.secondaryGrid().stepDeg != b.secondaryGrid().stepDeg)
    return false;
  for (size_t k = 0; k < a.samples().size(); ++k) {
    const auto &x = a.samples()[k], &y = b.samples()[k];
    if (x.rotationDeg != y.rotationDeg || x.sourceOffsetMm != y.sourceOffsetMm || x.detectorOffsetMm != y.detectorOffsetMm)
      return false;
  }
  return true;
}

// A valid 3 x 2 table as JSON, for mutation.
nlohmann::json smallTable() {
  nlohmann::json j = {{"format", kCalibrationFormat}, {"version", 1}, {"samples", nlohmann::json::array()}};
  for (double b : {-10.0, 10.0})
    for (double a : {-20.0, 0.0, 20.0})
      j["samples"].push_back({{"primary_deg", a}, {"secondary_deg", b}, {"rotation_deg", {0.01, -0.02, 0.03}},
                              {"source_offset_mm", {0.1, 0.2, 0.3}}, {"detector_offset_mm", {1.0, -0.5, 0.25}}});
  return j;
}

void expectRejected(const std::string& text, const std::string& expected) {
  auto r = parseCalibrationJson(text, "crafted.json");
  INFO(text.substr(0, 300));
  REQUIRE_FALSE(r.ok());
  INFO(r.error().message);
  CHECK(r.error().code == ErrorCode::InvalidFile);
  CHECK(r.error().message.find("crafted.json") != std::string::npos);
  CHECK(r.error().message.find(expected) != std::string::npos);
}

}  // namespace

TEST_CASE("calibration JSON round trips exactly, samples in any order", "[geometry][calibration][json]") {
  auto table = generateSyntheticCalibration(SyntheticCalibrationSpec{});
  REQUIRE(table.ok());
  const std::string dir = af::test::makeTempDir("calibration");
  REQUIRE(saveCalibration(dir + "/t.json", table.value()).ok());
  auto loaded = loadCalibration(dir + "/t.json");
  INFO((loaded.ok() ? "" : loaded.error().message));
  REQUIRE(loaded.ok());
  CHECK(sameTable(table.value(), loaded.value()));
  CHECK(loaded->primaryWraps());
  CHECK(loaded->description() == table->description());

  nlohmann::json shuffled = nlohmann::json::parse(calibrationToJson(table.value()));
  std::reverse(shuffled["samples"].begin(), shuffled["samples"].end());
  auto reordered = parseCalibrationJson(shuffled.dump(), "shuffled");
  REQUIRE(reordered.ok());
  CHECK(sameTable(table.value(), reordered.value()));
}

TEST_CASE("the shipped sample table matches its generator spec", "[geometry][calibration][json][sample-asset]") {
  auto expected = generateSyntheticCalibration(sampleCalibrationSpec());
  REQUIRE(expected.ok());
  if (const char* out = std::getenv("AF_WRITE_SAMPLE_CALIBRATION")) {
    REQUIRE(saveCalibration(out, expected.value()).ok());
    WARN("wrote " << out);
  }
  auto shipped = loadCalibration(kSamplePath);
  INFO((shipped.ok() ? "" : shipped.error().message));
  REQUIRE(shipped.ok());
  CHECK(sameTable(expected.value(), shipped.value()));
  CHECK(shipped->primaryWraps());
}

TEST_CASE("bad calibration files in the corpus are rejected", "[geometry][calibration][json]") {
  const std::pair<const char*, const char*> files[] = {
      {"duplicate_sample.json", "duplicate"},
      {"irregular_grid.json", "not evenly spaced"},
      {"missing_entry.json", "missing 'detector_offset_mm'"},
      {"non_finite.json", "number overflow"},  // 1e999: JSON has no inf or NaN
  };
  for (const auto& [name, expected] : files) {
    const std::string path = kDataDir + "/" + name;
    auto r = loadCalibration(path);
    INFO(path);
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK(r.error().message.find(path) != std::string::npos);
    CHECK(r.error().message.find(expected) != std::string::npos);
  }
  auto missing = loadCalibration(kDataDir + "/no_such_file.json");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == ErrorCode::IoError);
}

TEST_CASE("crafted bad calibration tables are rejected with a reason", "[geometry][calibration][json]") {
  REQUIRE(parseCalibrationJson(smallTable().dump(), "crafted.json").ok());
  expectRejected("{\"format\": ", "not valid JSON");
  expectRejected("{\"samples\": [NaN]}", "not valid JSON");
  expectRejected("[]", "object");
  auto j = smallTable();
  j["format"] = "something-else";
  expectRejected(j.dump(), "format");
  j = smallTable();
  j["version"] = 2;
  expectRejected(j.dump(), "version");
  j = smallTable();
  j["samples"] = nlohmann::json::array();
  expectRejected(j.dump(), "non-empty");
  j = smallTable();
  j["extra"] = 1;
  expectRejected(j.dump(), "unknown key 'extra'");
  j = smallTable();
  j["samples"][2]["rotation_deg"][1] = nullptr;  // what a NaN becomes in many writers
  expectRejected(j.dump(), "sample #2");
  j = smallTable();
  j["samples"][3]["source_offset_mm"] = {1, 2};
  expectRejected(j.dump(), "array of 3");
  j = smallTable();
  j["samples"][1]["detector_offset"] = {0, 0, 0};
  expectRejected(j.dump(), "unknown key 'detector_offset'");
  j = smallTable();
  j["samples"][4]["secondary_deg"] = "10";
  expectRejected(j.dump(), "must be a number");
  j = smallTable();
  j["samples"].erase(4);
  expectRejected(j.dump(), "no sample at primary 0 secondary 10");
  j = smallTable();
  j["samples"][5]["primary_deg"] = 0.0;  // duplicate of sample 4, leaves a hole
  expectRejected(j.dump(), "duplicate");
  j = smallTable();
  j["samples"][0]["detector_offset_mm"][0] = 500.0;
  expectRejected(j.dump(), "detector_offset_mm[0]: 500 is outside the valid range [-100, 100] mm");
  j = smallTable();
  for (auto& s : j["samples"]) s["secondary_deg"] = s["secondary_deg"].get<double>() * 10.0;  // -100, 100
  expectRejected(j.dump(), "secondary_deg: -100 is outside the valid range [-90, 90] deg");
  j = smallTable();
  j["samples"][5]["primary_deg"] = 20.5;  // off the grid
  expectRejected(j.dump(), "primary");
}

TEST_CASE("samples on a diagonal are refused as an incomplete grid before the grid is allocated", "[geometry][calibration][json]") {
  // Issue 18: 500 samples on a diagonal span a 500 x 500 grid; its 250000 nodes (18 MB) were
  // allocated before the completeness check.
  const std::string path = test::testDataDir() + "/bad_calibration/calibration_diagonal_samples.json";
  test::resetLargestAllocation();
  auto r = loadCalibration(path);
  REQUIRE_FALSE(r.ok());
  INFO(r.error().message);
  CHECK_THAT(r.error().message, Catch::Contains(path) && Catch::Contains("500 primary x 500 secondary") &&
                                    Catch::Contains("500 samples for 250000 grid nodes"));
  CHECK(test::largestAllocation() < (size_t(1) << 20));
}

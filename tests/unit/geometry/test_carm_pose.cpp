// Pose validation and pose files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>

#include "geometry/carm_geometry.h"
#include "geometry/carm_pose_json.h"
#include "geometry_test_util.h"
#include "support/test_paths.h"

using namespace af;
using namespace af::geometry;
using namespace af::geometry::test;

namespace {

void expectRejected(const std::function<void(CarmPose&)>& change, const std::string& field) {
  CarmPose pose = testPose(10, 10);
  change(pose);
  const Status s = validateCarmPose(pose);
  INFO("expected an error naming " << field);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().code == ErrorCode::InvalidArgument);
  CHECK(s.error().message.find(field) != std::string::npos);
  CHECK_FALSE(computeCarmGeometry(pose).ok());
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("non-physical poses are rejected with the field named", "[geometry][pose]") {
  const double nan = std::nan(""), inf = INFINITY;
  expectRejected([](CarmPose& p) { p.sodMm = p.sidMm; }, "sod_mm");
  expectRejected([](CarmPose& p) { p.sodMm = 1300; }, "sod_mm");
  expectRejected([](CarmPose& p) { p.sodMm = 0; }, "sod_mm");
  expectRejected([](CarmPose& p) { p.sodMm = -5; }, "sod_mm");
  expectRejected([&](CarmPose& p) { p.sidMm = nan; }, "sid_mm");
  expectRejected([](CarmPose& p) { p.sidMm = -1; }, "sid_mm");
  expectRejected([](CarmPose& p) { p.pixelPitchMm.x = 0; }, "pixel_mm");
  expectRejected([](CarmPose& p) { p.pixelPitchMm.y = -0.1; }, "pixel_mm");
  expectRejected([&](CarmPose& p) { p.pixelPitchMm.y = nan; }, "pixel_mm");
  expectRejected([&](CarmPose& p) { p.primaryDeg = nan; }, "primary_deg");
  expectRejected([&](CarmPose& p) { p.secondaryDeg = inf; }, "secondary_deg");
  expectRejected([&](CarmPose& p) { p.detectorRotationDeg = nan; }, "detector_rotation_deg");
  expectRejected([](CarmPose& p) { p.primaryDeg = 180.5; }, "primary_deg");
  expectRejected([](CarmPose& p) { p.secondaryDeg = -91; }, "secondary_deg");
  expectRejected([](CarmPose& p) { p.detectorWidthPx = 0; }, "detector_px");
  expectRejected([](CarmPose& p) { p.detectorHeightPx = -3; }, "detector_px");
  expectRejected([&](CarmPose& p) { p.principalPointOffsetMm.x = nan; }, "principal_point_offset_mm");
  expectRejected([&](CarmPose& p) { p.tableOffsetMm.z = inf; }, "table_offset_mm");
  expectRejected([&](CarmPose& p) { p.isocenterMm.y = nan; }, "isocenter_mm");
  expectRejected([](CarmPose& p) { p.clipNearMm = 0; }, "clip_near_mm");
  expectRejected([](CarmPose& p) { p.clipFarMm = p.clipNearMm; }, "clip_far_mm");
}

TEST_CASE("range limits are inclusive and option names can replace JSON keys", "[geometry][pose]") {
  for (double a : {-180.0, 180.0})
    for (double b : {-90.0, 90.0}) {
      CarmPose p = testPose(a, b);
      p.detectorRotationDeg = -180;
      CHECK(validateCarmPose(p).ok());
    }
  CarmPose p = testPose(0, 0);
  p.sodMm = 2000;
  CarmPoseFieldNames names;
  names.sod = "--sod";
  const Status s = validateCarmPose(p, names);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message.rfind("--sod:", 0) == 0);
}

TEST_CASE("pose files round trip and resolve the calibration path", "[geometry][pose]") {
  const std::string dir = af::test::makeTempDir("carm_pose");
  CarmPose pose = testPose(-33.5, 12.25);
  pose.detectorRotationDeg = 7;
  pose.principalPointOffsetMm = Vec2(1.5, -2);
  pose.tableOffsetMm = Vec3(1, 2, 3);
  pose.isocenterMm = Vec3(-4, 5, 6);
  pose.clipNearMm = 70;
  REQUIRE(saveCarmPose(dir + "/pose.json", pose, "cal.json").ok());
  auto loaded = loadCarmPoseFile(dir + "/pose.json");
  INFO((loaded.ok() ? "" : loaded.error().message));
  REQUIRE(loaded.ok());
  const CarmPose& q = loaded->pose;
  CHECK(q.primaryDeg == pose.primaryDeg);
  CHECK(q.secondaryDeg == pose.secondaryDeg);
  CHECK(q.detectorRotationDeg == 7);
  CHECK(q.pixelPitchMm == pose.pixelPitchMm);
  CHECK(q.principalPointOffsetMm == pose.principalPointOffsetMm);
  CHECK(q.tableOffsetMm == pose.tableOffsetMm);
  CHECK(q.isocenterMm == pose.isocenterMm);
  CHECK(q.clipNearMm == 70);
  CHECK(q.detectorWidthPx == 1000);
  CHECK(q.detectorHeightPx == 800);
  CHECK(loaded->calibrationPath == dir + "/cal.json");
  REQUIRE(loadCarmPose(dir + "/pose.json").ok());

  // Minimal file: required keys only, scalar pitch.
  const std::string minimal = writeFile(dir, "min.json",
      R"({"primary_deg": 30, "secondary_deg": -20, "sid_mm": 1100, "sod_mm": 750,
          "detector_px": [512, 256], "pixel_mm": 0.4})");
  auto m = loadCarmPose(minimal);
  REQUIRE(m.ok());
  CHECK(m->pixelPitchMm == Vec2(0.4, 0.4));
  CHECK(m->detectorRotationDeg == 0);
  CHECK(m->isocenterMm == Vec3(0.0));
}

TEST_CASE("bad pose files are rejected with the file and key named", "[geometry][pose]") {
  const std::string dir = af::test::makeTempDir("carm_pose_bad");
  const std::string base = R"("secondary_deg": 0, "sid_mm": 1200, "sod_mm": 800, "detector_px": [512, 512])";
  const std::pair<std::string, std::string> cases[] = {
      {R"({)" + base + R"(, "pixel_mm": 0.3})", "primary_deg"},                      // missing
      {R"({"primary_deg": null, )" + base + R"(, "pixel_mm": 0.3})", "primary_deg"}, // null (NaN)
      {R"({"primary_deg": 1e999, )" + base + R"(, "pixel_mm": 0.3})", "number overflow"},
      {R"({"primary_deg": "30", )" + base + R"(, "pixel_mm": 0.3})", "primary_deg"},
      {R"({"primary_deg": 0, )" + base + R"(, "pixel_mm": 0})", "pixel_mm"},
      {R"({"primary_deg": 0, )" + base + R"(, "pixel_mm": [0.3]})", "pixel_mm"},
      {R"({"primary_deg": 0, )" + base + R"(, "pixel_mm": 0.3, "sid": 1})", "unknown key 'sid'"},
      {R"({"primary_deg": 0, "secondary_deg": 0, "sid_mm": 800, "sod_mm": 800, "detector_px": [512, 512], "pixel_mm": 0.3})", "sod_mm"},
      {R"({"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200, "sod_mm": 800, "detector_px": [512.5, 512], "pixel_mm": 0.3})", "detector_px"},
      {R"({"primary_deg": 0, )" + base + R"(, "pixel_mm": 0.3, "calibration": 5})", "calibration"},
      {R"([1, 2])", "object"},
      {R"({"primary_deg": 0,)", "not valid JSON"},
  };
  int k = 0;
  for (const auto& [text, expected] : cases) {
    const std::string path = writeFile(dir, "bad" + std::to_string(k++) + ".json", text);
    auto r = loadCarmPose(path);
    INFO(text);
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK(r.error().message.find(expected) != std::string::npos);
    CHECK(r.error().message.find(path) != std::string::npos);
  }
  auto missing = loadCarmPose(dir + "/does_not_exist.json");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == ErrorCode::IoError);
}

TEST_CASE("a pose of finite values whose computed geometry would overflow is refused by its ranges", "[geometry][pose]") {
  // Issue 18: `carm --sid 1e308 --sod 1e307` passed every check of the inputs and printed null;
  // issue 17 then gave the SID a physical range, so such a pose no longer reaches the geometry.
  for (const auto& [sid, sod] : {std::pair{1e308, 1e307}, std::pair{1.7e308, 1.0}}) {
    CarmPose pose = testPose(0, 0);
    pose.sidMm = sid;
    pose.sodMm = sod;
    INFO("SID " << sid);
    const Status s = validateCarmPose(pose);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.error().message, Catch::Contains("sid_mm: ") && Catch::Contains("outside the valid range [100, 5000] mm"));
    CHECK_FALSE(computeCarmGeometry(pose).ok());
  }
  CHECK(computeCarmGeometry(testPose(0, 0)).ok());
}

TEST_CASE("every pose range is inclusive, and a value just outside names the field, the value and the range", "[geometry][pose]") {
  struct Case {
    const char* field;
    const InputRange& range;
    std::function<void(CarmPose&, double)> set;
  };
  const Case cases[] = {
      {"primary_deg", kPrimaryDegRange, [](CarmPose& p, double v) { p.primaryDeg = v; }},
      {"secondary_deg", kSecondaryDegRange, [](CarmPose& p, double v) { p.secondaryDeg = v; }},
      {"detector_rotation_deg", kDetectorRotationDegRange, [](CarmPose& p, double v) { p.detectorRotationDeg = v; }},
      {"sid_mm", kSidMmRange, [](CarmPose& p, double v) {
         p.sidMm = v;
         p.sodMm = 50;
       }},
      {"detector_px[0]", kDetectorPxRange, [](CarmPose& p, double v) { p.detectorWidthPx = int(v); }},
      {"detector_px[1]", kDetectorPxRange, [](CarmPose& p, double v) { p.detectorHeightPx = int(v); }},
      {"pixel_mm[0]", kPixelPitchMmRange, [](CarmPose& p, double v) { p.pixelPitchMm.x = v; }},
      {"pixel_mm[1]", kPixelPitchMmRange, [](CarmPose& p, double v) { p.pixelPitchMm.y = v; }},
      {"principal_point_offset_mm[1]", kPrincipalPointOffsetMmRange, [](CarmPose& p, double v) { p.principalPointOffsetMm.y = v; }},
      {"table_offset_mm[2]", kPositionMmRange, [](CarmPose& p, double v) { p.tableOffsetMm.z = v; }},
      {"isocenter_mm[0]", kPositionMmRange, [](CarmPose& p, double v) { p.isocenterMm.x = v; }},
  };
  for (const Case& c : cases) {
    INFO(c.field);
    const double step = c.range.integer ? 1.0 : 1e-6 * std::max(1.0, std::abs(c.range.max));
    for (double inside : {c.range.min, c.range.max}) {
      CarmPose p = testPose(0, 0);
      c.set(p, inside);
      CHECK(validateCarmPose(p).ok());
    }
    for (double outside : {c.range.min - step, c.range.max + step, double(NAN)}) {
      if (c.range.integer && std::isnan(outside)) continue;  // an int field holds no NaN
      CarmPose p = testPose(0, 0);
      c.set(p, outside);
      const Status s = validateCarmPose(p);
      REQUIRE_FALSE(s.ok());
      CHECK_THAT(s.error().message, Catch::Contains(std::string(c.field) + ": " + formatValue(outside)) &&
                                        Catch::Contains(describeRange(c.range)));
    }
  }
  CarmPose p = testPose(0, 0);
  p.sodMm = kSodMmRange.min - 0.5;
  CHECK_THAT(validateCarmPose(p).error().message, Catch::Contains("sod_mm: 9.5 is outside the valid range [10, 5000] mm"));
}

// Calibration tables: interpolation exact at the samples, continuous between and across +-180,
// and the calibrated model equal to the composition documented in carm_geometry.h.
#include <catch2/catch.hpp>

#include <cmath>
#include <tuple>

#include "geometry/calibration.h"
#include "geometry/calibration_synthetic.h"
#include "geometry/carm_geometry.h"
#include "geometry_test_util.h"

using namespace af;
using namespace af::geometry;
using namespace af::geometry::test;

namespace {

CalibrationTable syntheticTable(const SyntheticCalibrationSpec& spec = {}) {
  auto t = generateSyntheticCalibration(spec);
  INFO((t.ok() ? "" : t.error().message));
  REQUIRE(t.ok());
  return std::move(t).value();
}

double distance(const CalibrationDeviation& a, const CalibrationDeviation& b) {
  return std::max({glm::length(a.rotationDeg - b.rotationDeg), glm::length(a.sourceOffsetMm - b.sourceOffsetMm),
                   glm::length(a.detectorOffsetMm - b.detectorOffsetMm)});
}

bool equal(const CalibrationDeviation& a, const CalibrationDeviation& b) {
  return a.rotationDeg == b.rotationDeg && a.sourceOffsetMm == b.sourceOffsetMm &&
         a.detectorOffsetMm == b.detectorOffsetMm;
}

}  // namespace

TEST_CASE("interpolation is exact at every sample", "[geometry][calibration]") {
  const CalibrationTable t = syntheticTable();
  REQUIRE(t.primaryWraps());
  for (int j = 0; j < t.secondaryGrid().count; ++j)
    for (int i = 0; i < t.primaryGrid().count; ++i) {
      const double a = t.primaryGrid().angleDeg(i), b = t.secondaryGrid().angleDeg(j);
      CHECK(equal(t.interpolate(a, b), t.sample(i, j)));
      const CalibrationCell c = t.locate(a, b);
      CHECK(c.primary0 == i);
      CHECK(c.primaryFraction == 0.0);
      CHECK_FALSE(c.clamped);
    }
  // +180 is the -180 sample of a wrapping grid.
  CHECK(equal(t.interpolate(180.0, 30.0), t.sample(0, 8)));
}

TEST_CASE("interpolation is bilinear, continuous across cells and across +-180", "[geometry][calibration]") {
  const CalibrationTable t = syntheticTable();
  // Midpoint of a cell is the mean of its four corners.
  const CalibrationDeviation mid = t.interpolate(-172.5, -82.5);
  const auto& s00 = t.sample(0, 0), &s10 = t.sample(1, 0), &s01 = t.sample(0, 1), &s11 = t.sample(1, 1);
  CHECK(glm::length(mid.detectorOffsetMm -
                    0.25 * (s00.detectorOffsetMm + s10.detectorOffsetMm + s01.detectorOffsetMm + s11.detectorOffsetMm)) < 1e-12);
  // The wrap cell (165 .. 180 = -180) blends the last and the first column.
  const CalibrationDeviation wrap = t.interpolate(172.5, 0.0);
  CHECK(glm::length(wrap.sourceOffsetMm - 0.5 * (t.sample(23, 6).sourceOffsetMm + t.sample(0, 6).sourceOffsetMm)) < 1e-12);
  CHECK(distance(t.interpolate(180.0 - 1e-7, 10.0), t.interpolate(-180.0 + 1e-7, 10.0)) < 1e-6);

  // Lipschitz bound: no jump anywhere, including at cell boundaries (every 15 deg).
  const double stepDeg = 0.01;
  double maxJump = 0.0;
  for (double b = -90.0; b <= 90.0; b += 7.5)
    for (double a = -180.0; a < 180.0; a += stepDeg) {
      maxJump = std::max(maxJump, distance(t.interpolate(a, b), t.interpolate(a + stepDeg, b)));
      maxJump = std::max(maxJump, distance(t.interpolate(a, b), t.interpolate(a, std::min(b + stepDeg, 90.0))));
    }
  // Sample-to-sample differences are at most a few mm per 15 deg: 0.01 deg moves < 0.01 mm.
  CHECK(maxJump < 0.01);
  for (double boundary : {-165.0, 0.0, 45.0}) {
    CHECK(distance(t.interpolate(boundary - 1e-8, 33.0), t.interpolate(boundary + 1e-8, 33.0)) < 1e-8);
    CHECK(distance(t.interpolate(-20.0, boundary / 2 - 1e-8), t.interpolate(-20.0, boundary / 2 + 1e-8)) < 1e-8);
  }
}

TEST_CASE("a partial grid holds its edge values outside and says so", "[geometry][calibration]") {
  SyntheticCalibrationSpec spec;
  spec.primary = AngleGrid{-120.0, 20.0, 13};  // -120 .. 120
  spec.secondary = AngleGrid{-45.0, 15.0, 7};  // -45 .. 45
  const CalibrationTable t = syntheticTable(spec);
  CHECK_FALSE(t.primaryWraps());
  CHECK(t.covers(120.0, 45.0));
  CHECK_FALSE(t.covers(150.0, 0.0));
  CHECK_FALSE(t.covers(0.0, -60.0));
  CHECK(t.locate(150.0, 0.0).clamped);
  CHECK(equal(t.interpolate(170.0, 80.0), t.sample(12, 6)));
  CHECK(equal(t.interpolate(-179.0, -90.0), t.sample(0, 0)));
}

TEST_CASE("the calibrated model is R (Q s0 + ds), R (Q d0 + dd), axes R Q Dr B0", "[geometry][calibration]") {
  const CalibrationTable t = syntheticTable();
  for (const auto& [a, b, rot] : {std::tuple{30.0, 20.0, 0.0}, std::tuple{-100.0, -70.0, 25.0},
                                  std::tuple{172.5, 90.0, -90.0}, std::tuple{15.0, 15.0, 0.0}}) {
    CarmPose pose = testPose(a, b);
    pose.detectorRotationDeg = rot;
    pose.principalPointOffsetMm = Vec2(6, -4);
    pose.tableOffsetMm = Vec3(3, -2, 10);
    pose.isocenterMm = Vec3(1, 1, 1);
    const CarmGeometry g = geometryOf(pose, &t);
    CHECK(g.calibrated);
    const CalibrationDeviation dev = t.interpolate(a, b);
    const Mat4 r = rotationZ(degToRad(a)) * rotationX(degToRad(b));
    const Mat4 q = rigidFromRotationVector(dev.rotationDeg * (kPi / 180.0), Vec3(0.0));
    const Mat4 dr = rotationY(degToRad(rot));
    const Vec3 u0(-1, 0, 0), v0(0, 0, -1), n0(0, -1, 0);
    const Vec3 iso = pose.isocenterMm - pose.tableOffsetMm;
    const Vec3 s = iso + transformVector(r, transformVector(q, {0, -800, 0}) + dev.sourceOffsetMm);
    const Vec3 d = iso + transformVector(r, transformVector(q, Vec3(0, 400, 0) - transformVector(dr, 6.0 * u0 - 4.0 * v0)) +
                                                 dev.detectorOffsetMm);
    const Mat4 axes = r * q * dr;
    const Vec3 u = transformVector(axes, u0), v = transformVector(axes, v0), n = transformVector(axes, n0);
    CHECK(glm::length(g.sourceWorld - s) < 1e-9);
    CHECK(glm::length(g.detectorCenterWorld - d) < 1e-9);
    CHECK(glm::length(g.detectorUWorld - u) < 1e-12);
    CHECK(glm::length(g.detectorVWorld - v) < 1e-12);
    CHECK(glm::length(g.detectorNormalWorld - n) < 1e-12);
    // Ray-plane intersection from the actual source, independent of the matrices.
    for (const Vec3& x : {Vec3(0, 0, 0), Vec3(40, -30, 25), Vec3(-70, 10, -60)}) {
      const double tHit = glm::dot(d - s, n) / glm::dot(x - s, n);
      const Vec3 hit = s + tHit * (x - s);
      const Vec2 expected = g.detectorCenterPx() + Vec2(glm::dot(hit - d, u), glm::dot(hit - d, v)) / g.pixelPitchMm;
      const Vec2 got = project(g, x).pixel;
      CHECK(glm::length(got - expected) < 1e-8);
    }
    // Deviations of a few mm / tenths of a degree move the isocenter by a few pixels, not more.
    const CarmGeometry ideal = geometryOf(pose);
    const double shiftPx = glm::length(project(g, iso).pixel - project(ideal, iso).pixel);
    CHECK(shiftPx < 60.0);
    CHECK(orthonormalityError(g.detectorFromWorld) < 1e-14);
  }
}

TEST_CASE("a zero table gives exactly the ideal geometry", "[geometry][calibration]") {
  auto t = CalibrationTable::create({-180, 90, 4}, {-90, 90, 3}, std::vector<CalibrationDeviation>(12));
  REQUIRE(t.ok());
  const CarmPose pose = testPose(33, -44);
  CHECK(maxAbsDiff(geometryOf(pose, &t.value()).pixelFromWorld, geometryOf(pose).pixelFromWorld) == 0.0);
}

TEST_CASE("invalid tables are rejected, not averaged", "[geometry][calibration]") {
  const auto make = [](AngleGrid p, AngleGrid s, std::vector<CalibrationDeviation> v) {
    return CalibrationTable::create(p, s, std::move(v));
  };
  const std::vector<CalibrationDeviation> four(4);
  CHECK_FALSE(make({0, 10, 1}, {0, 10, 4}, four).ok());                 // one primary angle
  CHECK_FALSE(make({0, 0, 2}, {0, 10, 2}, four).ok());                  // zero step
  CHECK_FALSE(make({0, std::nan(""), 2}, {0, 10, 2}, four).ok());
  CHECK_FALSE(make({0, 10, 2}, {0, 10, 2}, std::vector<CalibrationDeviation>(3)).ok());
  CHECK_FALSE(make({170, 20, 2}, {0, 10, 2}, four).ok());               // primary beyond 180
  CHECK_FALSE(make({0, 10, 2}, {85, 10, 2}, four).ok());                // secondary beyond 90
  auto bad = four;
  bad[2].sourceOffsetMm.y = std::nan("");
  CHECK_FALSE(make({0, 10, 2}, {0, 10, 2}, bad).ok());
  bad = four;
  bad[1].rotationDeg = Vec3(0, 0, 12);
  CHECK_FALSE(make({0, 10, 2}, {0, 10, 2}, bad).ok());
  bad = four;
  bad[3].detectorOffsetMm.x = 250;
  CHECK_FALSE(make({0, 10, 2}, {0, 10, 2}, bad).ok());
  // -180 and 180 are the same pose: different values there are a measurement error.
  std::vector<CalibrationDeviation> ends(5 * 2);
  ends[4].detectorOffsetMm.x = 0.5;
  auto r = make({-180, 90, 5}, {0, 10, 2}, ends);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("same pose") != std::string::npos);
  ends[0].detectorOffsetMm.x = 0.5;
  CHECK(make({-180, 90, 5}, {0, 10, 2}, ends).ok());
}

TEST_CASE("synthetic tables are seeded, smooth and of realistic size", "[geometry][calibration]") {
  const CalibrationTable a = syntheticTable(), b = syntheticTable();
  SyntheticCalibrationSpec other;
  other.seed = 99;
  const CalibrationTable c = syntheticTable(other);
  double maxRot = 0, maxDet = 0, maxSrc = 0, diffSeed = 0;
  for (size_t k = 0; k < a.samples().size(); ++k) {
    CHECK(equal(a.samples()[k], b.samples()[k]));
    diffSeed = std::max(diffSeed, distance(a.samples()[k], c.samples()[k]));
    maxRot = std::max(maxRot, glm::length(a.samples()[k].rotationDeg));
    maxDet = std::max(maxDet, glm::length(a.samples()[k].detectorOffsetMm));
    maxSrc = std::max(maxSrc, glm::length(a.samples()[k].sourceOffsetMm));
  }
  CHECK(diffSeed > 1e-3);
  CHECK(maxRot > 0.05);
  CHECK(maxRot < 0.6);
  CHECK(maxDet > 1.0);
  CHECK(maxDet < 5.0);
  CHECK(maxSrc > 0.3);
  CHECK(maxSrc < 3.0);
}

// Every pose of the C-arm's range, 1 degree apart, poles included: finite matrices, rigid views.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "geometry/calibration_synthetic.h"
#include "geometry/carm_geometry.h"
#include "geometry/sincos_deg.h"
#include "geometry_test_util.h"

using namespace af;
using namespace af::geometry;
using namespace af::geometry::test;

namespace {

struct SweepStats {
  double maxOrtho = 0, maxDetError = 0, maxRoundTripPx = 0, maxIsoErrorPx = 0;
  int nonFinite = 0, failures = 0, poses = 0;
};

SweepStats sweep(const CalibrationTable* calibration, double detectorRotationDeg) {
  SweepStats s;
  CarmPose pose = testPose(0, 0);
  pose.detectorRotationDeg = detectorRotationDeg;
  pose.principalPointOffsetMm = Vec2(2.0, -3.0);
  CarmGeometry g;
  for (int a = -180; a <= 180; ++a) {
    for (int b = -90; b <= 90; ++b) {
      pose.primaryDeg = a;
      pose.secondaryDeg = b;
      ++s.poses;
      if (!updateCarmGeometry(pose, calibration, g).ok()) {
        ++s.failures;
        continue;
      }
      const Mat4* mats[] = {&g.detectorFromWorld, &g.projection, &g.pixelFromWorld, &g.clipFromWorld};
      for (const Mat4* m : mats) s.nonFinite += allFinite(*m) ? 0 : 1;
      s.maxOrtho = std::max(s.maxOrtho, orthonormalityError(g.detectorFromWorld));
      s.maxDetError = std::max(s.maxDetError, std::abs(det3(g.detectorFromWorld) - 1.0));
      const Vec2 corner(3.0, 790.0);
      const ProjectedPoint q = project(g, pixelRay(g, corner).at(700.0));
      s.maxRoundTripPx = std::max(s.maxRoundTripPx, glm::length(q.pixel - corner));
      if (!calibration) {
        const Vec2 iso = project(g, Vec3(0.0)).pixel;
        const Vec2 expected = g.detectorCenterPx() + Vec2(2.0, -3.0) / g.pixelPitchMm;
        s.maxIsoErrorPx = std::max(s.maxIsoErrorPx, glm::length(iso - expected));
      }
    }
  }
  return s;
}

}  // namespace

TEST_CASE("sweep primary -180..180, secondary -90..90: finite, orthonormal to 1e-12, det +1", "[geometry][sweep]") {
  auto table = generateSyntheticCalibration(SyntheticCalibrationSpec{});
  REQUIRE(table.ok());
  for (const CalibrationTable* cal : {static_cast<const CalibrationTable*>(nullptr), static_cast<const CalibrationTable*>(&table.value())}) {
    for (double rot : {0.0, 33.0, -180.0}) {
      const SweepStats s = sweep(cal, rot);
      INFO("calibrated " << (cal != nullptr) << " detector rotation " << rot);
      CHECK(s.poses == 361 * 181);
      CHECK(s.failures == 0);
      CHECK(s.nonFinite == 0);
      CHECK(s.maxOrtho < 1e-12);
      CHECK(s.maxDetError < 1e-12);
      CHECK(s.maxRoundTripPx < 1e-9);
      CHECK(s.maxIsoErrorPx < 1e-9);
    }
  }
}

TEST_CASE("poles: the beam is along +-z and neighbouring poses stay close", "[geometry][sweep]") {
  for (double b : {-90.0, 90.0}) {
    for (double a : {-180.0, -45.0, 0.0, 90.0, 180.0}) {
      const CarmGeometry g = geometryOf(testPose(a, b));
      // CRA 90: detector above the head, source below the feet.
      CHECK(g.detectorCenterWorld.z == Approx(b > 0 ? 400.0 : -400.0));
      CHECK(std::abs(g.detectorCenterWorld.x) < 1e-12);
      CHECK(std::abs(g.detectorCenterWorld.y) < 1e-12);
      const CarmGeometry near = geometryOf(testPose(a, b > 0 ? b - 1e-7 : b + 1e-7));
      CHECK(maxAbsDiff(g.pixelFromWorld, near.pixelFromWorld) < 1e-3);
    }
  }
  // Primary -180 and 180 are one pose.
  const CarmGeometry m = geometryOf(testPose(-180, 25)), p = geometryOf(testPose(180, 25));
  CHECK(maxAbsDiff(m.pixelFromWorld, p.pixelFromWorld) < 1e-9);
}

TEST_CASE("sinCosDeg matches std::sin/cos and is exact at quarter turns", "[geometry][sweep]") {
  std::mt19937_64 rng(3);
  double maxError = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double deg = (static_cast<double>(rng() >> 11) / 9007199254740992.0 - 0.5) * 1440.0;
    const SinCos sc = sinCosDeg(deg);
    // Reference in long double: degToRad(deg) in double would itself be off by ~1e-15 at 700 deg.
    const long double x = static_cast<long double>(deg) * 3.14159265358979323846264338327950288L / 180.0L;
    maxError = std::max({maxError, std::abs(sc.sin - static_cast<double>(std::sin(x))),
                         std::abs(sc.cos - static_cast<double>(std::cos(x)))});
  }
  CHECK(maxError < 3e-16);
  for (int q = -8; q <= 8; ++q) {
    const SinCos sc = sinCosDeg(90.0 * q);
    const int m = ((q % 4) + 4) % 4;
    CHECK(sc.sin == (m == 1 ? 1.0 : m == 3 ? -1.0 : 0.0));
    CHECK(sc.cos == (m == 0 ? 1.0 : m == 2 ? -1.0 : 0.0));
  }
  CHECK(std::isnan(sinCosDeg(std::nan("")).sin));
  CHECK(std::isnan(sinCosDeg(INFINITY).cos));
}

// C-arm geometry where the math is most fragile: secondary angle at +-90 (the poles of the
// Rz(alpha) * Rx(beta) parametrisation), primary at +-180, SID/SOD close to each other and far
// apart, huge SIDs, isocenters far from the origin. Every geometry must be finite, its frame
// orthonormal, and project/pixelRay must round-trip.
#include <catch2/catch.hpp>

#include <cmath>

#include "geometry/carm_geometry.h"

using namespace af;
using namespace af::geometry;

namespace {

void checkGeometry(const CarmPose& pose) {
  auto g = computeCarmGeometry(pose);
  INFO("primary " << pose.primaryDeg << " secondary " << pose.secondaryDeg << " sid " << pose.sidMm << " sod "
                  << pose.sodMm << " iso " << pose.isocenterMm.x);
  REQUIRE(g.ok());
  CHECK(allFinite(g->pixelFromWorld));
  CHECK(allFinite(g->clipFromWorld));
  CHECK(allFinite(g->detectorFromWorld));
  CHECK(allFinite(g->sourceWorld));
  const Vec3 u = g->detectorUWorld, v = g->detectorVWorld, n = g->detectorNormalWorld;
  CHECK(std::abs(glm::length(u) - 1.0) < 1e-12);
  CHECK(std::abs(glm::length(v) - 1.0) < 1e-12);
  CHECK(std::abs(glm::length(n) - 1.0) < 1e-12);
  CHECK(std::abs(glm::dot(u, v)) < 1e-12);
  CHECK(std::abs(glm::dot(u, n)) < 1e-12);
  CHECK(std::abs(glm::dot(v, n)) < 1e-12);
  // Source to detector-plane distance is the SID (ideal geometry).
  const double sid = glm::dot(g->sourceWorld - g->detectorCenterWorld, n);
  CHECK(std::abs(sid - pose.sidMm) < 1e-9 * std::max(1.0, pose.sidMm));
  // Pixel round trips lose what double keeps of the world coordinates, amplified by the
  // magnification (SID / SOD) and divided by the pitch: at iso 1e5 mm and SID / SOD 500 that
  // is ~1e-7 px (it was ~1e-4 px at SOD 1e-3 mm, before the ranges). The tolerance follows that conditioning (1e-6 px for ordinary poses).
  const double lever = (glm::length(pose.isocenterMm) + pose.sidMm) * (pose.sidMm / pose.sodMm) / pose.pixelPitchMm.x;
  const double tolPx = std::max(1e-6, 1e-14 * lever);
  // The isocenter projects to the detector centre (no principal point offset).
  const ProjectedPoint iso = project(*g, pose.isocenterMm);
  CHECK(iso.inFront());
  CHECK(std::abs(iso.pixel.x - g->detectorCenterPx().x) < tolPx);
  CHECK(std::abs(iso.pixel.y - g->detectorCenterPx().y) < tolPx);
  // Pixel -> ray -> point at the isocenter depth -> pixel.
  for (const Vec2 px : {Vec2(0, 0), Vec2(pose.detectorWidthPx - 1, 0), Vec2(17.25, pose.detectorHeightPx - 1.5)}) {
    const Ray ray = pixelRay(*g, px);
    CHECK(std::abs(glm::length(ray.direction) - 1.0) < 1e-12);
    const Vec3 p = ray.at(pose.sodMm);
    const ProjectedPoint back = project(*g, p);
    CHECK(back.inFront());
    CHECK(std::abs(back.pixel.x - px.x) < tolPx);
    CHECK(std::abs(back.pixel.y - px.y) < tolPx);
    const Vec3 onDetector = pixelToDetectorPointWorld(*g, px);
    CHECK(std::abs(glm::dot(onDetector - g->detectorCenterWorld, n)) < 1e-9 * std::max(1.0, pose.sidMm));
  }
}

}  // namespace

TEST_CASE("C-arm geometry stays finite and orthonormal at the poles and at +-180", "[stress][carm]") {
  for (double secondary : {-90.0, -89.999999, -45.0, 0.0, 89.999999, 90.0})
    for (double primary : {-180.0, -179.999999, -90.0, 0.0, 1e-9, 90.0, 180.0})
      for (double rotation : {-180.0, 0.0, 180.0}) {
        CarmPose pose;
        pose.primaryDeg = primary;
        pose.secondaryDeg = secondary;
        pose.detectorRotationDeg = rotation;
        pose.detectorWidthPx = 64;
        pose.detectorHeightPx = 48;
        checkGeometry(pose);
      }
}

TEST_CASE("C-arm geometry at extreme SID/SOD ratios and far isocenters", "[stress][carm]") {
  struct Case {
    double sid, sod;
  };
  // The corners of the valid ranges (carm_pose.h: SID 100..5000 mm, SOD 10..5000 mm and below
  // the SID): the largest magnification (5000 / 10), SID and SOD 1 um apart, the smallest SID.
  for (const Case c : {Case{1200.0, 10.0}, Case{1200.0, 1199.999}, Case{100.0, 50.0}, Case{5000.0, 2500.0},
                       Case{5000.0, 10.0}, Case{100.0, 10.0}}) {
    for (double iso : {0.0, 1e5, -1e5}) {
      CarmPose pose;
      pose.sidMm = c.sid;
      pose.sodMm = c.sod;
      pose.isocenterMm = Vec3(iso, -iso * 0.5, iso * 0.25);
      pose.primaryDeg = 33.0;
      pose.secondaryDeg = -90.0;
      pose.detectorWidthPx = 32;
      pose.detectorHeightPx = 32;
      pose.clipNearMm = std::min(pose.sodMm * 0.5, 50.0);
      pose.clipFarMm = std::max(2000.0, 2.0 * c.sid);
      checkGeometry(pose);
    }
  }
}

TEST_CASE("Impossible C-arm poses are refused with typed errors, never NaN geometry", "[stress][carm]") {
  const double nan = std::nan("");
  const double inf = HUGE_VAL;
  for (int field = 0; field < 8; ++field)
    for (double bad : {nan, inf, -inf}) {
      CarmPose pose;
      switch (field) {
        case 0: pose.primaryDeg = bad; break;
        case 1: pose.secondaryDeg = bad; break;
        case 2: pose.sidMm = bad; break;
        case 3: pose.sodMm = bad; break;
        case 4: pose.isocenterMm.x = bad; break;
        case 5: pose.tableOffsetMm.z = bad; break;
        case 6: pose.pixelPitchMm.x = bad; break;
        default: pose.detectorRotationDeg = bad; break;
      }
      auto g = computeCarmGeometry(pose);
      INFO("field " << field << " value " << bad);
      REQUIRE_FALSE(g.ok());
      CHECK(g.error().code == ErrorCode::InvalidArgument);
    }
  CarmPose beyond;
  beyond.secondaryDeg = 90.0 + 1e-6;
  CHECK_FALSE(computeCarmGeometry(beyond).ok());
  // Outside the valid SID / SOD ranges (what this test stressed before the ranges existed).
  struct Outside {
    double sid, sod;
  };
  for (const Outside o : {Outside{1200.0, 1e-3}, Outside{1e5, 5e4}, Outside{1e5, 1.0}, Outside{99.999, 50.0}}) {
    CarmPose pose;
    pose.sidMm = o.sid;
    pose.sodMm = o.sod;
    auto g = computeCarmGeometry(pose);
    INFO("sid " << o.sid << " sod " << o.sod);
    REQUIRE_FALSE(g.ok());
    CHECK(g.error().code == ErrorCode::InvalidArgument);
    CHECK(g.error().message.find("valid range") != std::string::npos);
  }
  CarmPose sodPastSid;
  sodPastSid.sodMm = sodPastSid.sidMm;
  CHECK_FALSE(computeCarmGeometry(sodPastSid).ok());
}

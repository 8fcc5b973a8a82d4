// perspectiveFromCarm: the DRR's rays are the C-arm's rays. A world point anywhere on the ray from
// the source to pixel (u, v) of the DRR set-up must project (geometry::project) to (u, v), for
// ideal and calibrated poses, offset principal points and detector rotation.
#include <catch2/catch.hpp>

#include "geometry/calibration_json.h"
#include "render/drr_geometry.h"

using namespace af;

TEST_CASE("perspectiveFromCarm rays project back onto their own pixels", "[fluoro][drr-geometry]") {
  const auto table = geometry::loadCalibration(std::string(AF_ASSETS_DIR) + "/calibration/sample_calibration.json");
  REQUIRE(table.ok());
  struct Case {
    double primary, secondary, rotation;
    Vec2 principal;
    bool calibrated;
  };
  const Case cases[] = {{0, 0, 0, {0, 0}, false},   {90, 0, 0, {0, 0}, false},  {0, 30, 0, {0, 0}, false},
                        {30, 20, 0, {0, 0}, false}, {-45, -15, 12, {6, -4}, false}, {30, 20, 0, {0, 0}, true},
                        {-120, 35, -7, {3, 2}, true}};
  for (const Case& c : cases) {
    geometry::CarmPose pose;
    pose.primaryDeg = c.primary;
    pose.secondaryDeg = c.secondary;
    pose.detectorRotationDeg = c.rotation;
    pose.principalPointOffsetMm = c.principal;
    pose.detectorWidthPx = 200;
    pose.detectorHeightPx = 150;
    pose.pixelPitchMm = {0.6, 0.5};
    pose.tableOffsetMm = {4, -3, 10};
    const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose, c.calibrated ? &*table : nullptr).value();
    const PerspectiveProjection p = render::perspectiveFromCarm(g, 0.5);
    REQUIRE(validatePerspectiveProjection(p).ok());
    CHECK(p.width == 200);
    CHECK(p.height == 150);
    CHECK(p.stepMm == 0.5);
    for (const Vec2 pixel : {Vec2(0, 0), Vec2(199, 0), Vec2(0, 149), Vec2(123, 77), Vec2(99.5, 74.5)}) {
      const Vec3 onDetector = p.pixelOriginMm + pixel.x * p.duMm + pixel.y * p.dvMm;
      for (double f : {0.3, 0.6667, 1.0}) {  // through the patient and on the detector itself
        const geometry::ProjectedPoint q = geometry::project(g, p.sourceMm + f * (onDetector - p.sourceMm));
        INFO("pose " << c.primary << "/" << c.secondary << " calibrated " << c.calibrated << " pixel " << pixel.x << ","
                     << pixel.y << " fraction " << f);
        CHECK(q.inFront());
        CHECK(std::abs(q.pixel.x - pixel.x) < 1e-9);
        CHECK(std::abs(q.pixel.y - pixel.y) < 1e-9);
      }
    }
  }
}

TEST_CASE("a projection finite in double but beyond the kernel's 32-bit floats is refused", "[fluoro][drr-geometry]") {
  // Issue 18: a pose with sid_mm 1e300 had a finite geometry, but its source at 1e299 mm is inf
  // as a float and every line integral was NaN (printed as null with exit 0). The pose's SID
  // range (issue 17) now refuses such a pose first; the kernel's own limit stays, checked here on
  // a projection built directly with its source that far out.
  geometry::CarmPose pose;
  pose.detectorWidthPx = pose.detectorHeightPx = 64;
  pose.pixelPitchMm = {1.0, 1.0};
  PerspectiveProjection far = render::perspectiveFromCarm(geometry::computeCarmGeometry(pose).value(), 0.5);
  CHECK(validatePerspectiveProjection(far).ok());
  far.sourceMm.y = -9e299;
  const Status s = validatePerspectiveProjection(far);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error().message, Catch::Contains("projection geometry reaches 9e+299 mm") && Catch::Contains("1e7 mm"));
  pose.sidMm = 1e300;
  pose.sodMm = 1e299;
  CHECK_FALSE(geometry::computeCarmGeometry(pose).ok());
}

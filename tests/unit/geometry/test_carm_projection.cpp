// Projections of known points against closed-form pinhole formulas derived by hand from the
// DESIGN.md convention (not from the model's own vectors).
#include <catch2/catch.hpp>

#include "geometry/carm_geometry.h"
#include "geometry_test_util.h"

using namespace af;
using namespace af::geometry;
using namespace af::geometry::test;

namespace {

const Vec3 kPoints[] = {{0, 0, 0}, {10, 0, 0}, {0, 0, 10}, {0, 50, 0}, {-35.5, 20, 42}, {60, -80, -25}};

void checkPixel(const CarmGeometry& g, const Vec3& p, double u, double v) {
  const ProjectedPoint q = project(g, p);
  INFO("point " << p.x << " " << p.y << " " << p.z);
  CHECK(q.pixel.x == Approx(u).margin(1e-9));
  CHECK(q.pixel.y == Approx(v).margin(1e-9));
}

}  // namespace

TEST_CASE("AP 0/0 projects with u = cx - x SID/(y+SOD)/pitch, v = cy - z SID/(y+SOD)/pitch", "[geometry][carm]") {
  const CarmPose pose = testPose(0, 0);
  const CarmGeometry g = geometryOf(pose);
  const double cx = 499.5, cy = 399.5;
  for (const Vec3& p : kPoints) {
    const double s = 1200.0 / (p.y + 800.0);
    checkPixel(g, p, cx + (-p.x) * s / 0.2, cy + (-p.z) * s / 0.25);
    CHECK(project(g, p).depthMm == Approx(p.y + 800.0));
  }
  // Patient left (-x) lands right of the centre, the head (+z) above it.
  CHECK(project(g, {-10, 0, 0}).pixel.x > cx);
  CHECK(project(g, {0, 0, 10}).pixel.y < cy);
  CHECK(g.sourceWorld == Vec3(0, -800, 0));
  CHECK(g.detectorCenterWorld == Vec3(0, 400, 0));
}

TEST_CASE("LAO 90 puts the detector on the patient's left: u = cx - y s, v = cy - z s, s = SID/(SOD - x)", "[geometry][carm]") {
  const CarmGeometry g = geometryOf(testPose(90, 0));
  for (const Vec3& p : kPoints) {
    const double s = 1200.0 / (800.0 - p.x);
    checkPixel(g, p, 499.5 + (-p.y) * s / 0.2, 399.5 + (-p.z) * s / 0.25);
  }
  CHECK(g.detectorCenterWorld.x == Approx(-400));
  CHECK(g.sourceWorld.x == Approx(800));
}

TEST_CASE("RAO 90 mirrors LAO 90: u = cx + y s, s = SID/(SOD + x)", "[geometry][carm]") {
  const CarmGeometry g = geometryOf(testPose(-90, 0));
  for (const Vec3& p : kPoints) {
    const double s = 1200.0 / (800.0 + p.x);
    checkPixel(g, p, 499.5 + p.y * s / 0.2, 399.5 + (-p.z) * s / 0.25);
  }
}

TEST_CASE("CRA 30 tilts the detector towards the head", "[geometry][carm]") {
  const CarmGeometry g = geometryOf(testPose(0, 30));
  const double cb = std::sqrt(3.0) / 2, sb = 0.5;
  for (const Vec3& p : kPoints) {
    const double s = 1200.0 / (p.y * cb + p.z * sb + 800.0);
    checkPixel(g, p, 499.5 + (-p.x) * s / 0.2, 399.5 + (p.y * sb - p.z * cb) * s / 0.25);
  }
  CHECK(g.detectorCenterWorld.z == Approx(400 * sb));
  CHECK(g.detectorCenterWorld.y == Approx(400 * cb));
}

TEST_CASE("LAO 30 CRA 20 matches the closed form of Rz(30) Rx(20)", "[geometry][carm]") {
  const CarmGeometry g = geometryOf(testPose(30, 20));
  const double ca = std::cos(kPi / 6), sa = 0.5, cb = std::cos(kPi / 9), sb = std::sin(kPi / 9);
  for (const Vec3& p : kPoints) {
    // Columns of Rz(a) Rx(b): x' = (ca, sa, 0), y' = (-sa cb, ca cb, sb), z' = (sa sb, -ca sb, cb).
    const double depth = -sa * cb * p.x + ca * cb * p.y + sb * p.z + 800.0;
    const double a = -(ca * p.x + sa * p.y), b = -(sa * sb * p.x - ca * sb * p.y + cb * p.z);
    const double s = 1200.0 / depth;
    checkPixel(g, p, 499.5 + a * s / 0.2, 399.5 + b * s / 0.25);
  }
}

TEST_CASE("detector rotation turns detector-plane coordinates by (c a - s b, s a + c b)", "[geometry][carm]") {
  for (double rotDeg : {90.0, -25.0, 180.0}) {
    CarmPose pose = testPose(30, 20);
    const CarmGeometry g0 = geometryOf(pose);
    pose.detectorRotationDeg = rotDeg;
    const CarmGeometry g = geometryOf(pose);
    const double c = std::cos(degToRad(rotDeg)), s = std::sin(degToRad(rotDeg));
    for (const Vec3& p : kPoints) {
      const Vec2 ab = (project(g0, p).pixel - g0.detectorCenterPx()) * g0.pixelPitchMm;
      const Vec2 rotated(c * ab.x - s * ab.y, s * ab.x + c * ab.y);
      const Vec2 expected = g.detectorCenterPx() + rotated / g.pixelPitchMm;
      checkPixel(g, p, expected.x, expected.y);
    }
    // The source and the central ray do not move.
    CHECK(glm::length(g.sourceWorld - g0.sourceWorld) < 1e-12);
    CHECK(glm::length(g.detectorNormalWorld - g0.detectorNormalWorld) < 1e-15);
  }
  // 90 degrees at AP: anatomy turns clockwise on the displayed image (right -> down).
  CarmPose pose = testPose(0, 0);
  pose.detectorRotationDeg = 90;
  const CarmGeometry g = geometryOf(pose);
  const Vec2 left = project(g, {-10, 0, 0}).pixel - g.detectorCenterPx();  // right of centre at 0
  CHECK(left.x == Approx(0).margin(1e-9));
  CHECK(left.y > 0);
}

TEST_CASE("principal point offset shifts every projection by offset / pitch", "[geometry][carm]") {
  for (double rotDeg : {0.0, 40.0}) {
    CarmPose pose = testPose(30, 20);
    pose.detectorRotationDeg = rotDeg;
    const CarmGeometry g0 = geometryOf(pose);
    pose.principalPointOffsetMm = Vec2(12.0, -7.5);
    const CarmGeometry g = geometryOf(pose);
    for (const Vec3& p : kPoints) {
      const Vec2 expected = project(g0, p).pixel + Vec2(12.0 / 0.2, -7.5 / 0.25);
      checkPixel(g, p, expected.x, expected.y);
    }
    const Vec2 iso = project(g, {0, 0, 0}).pixel;
    CHECK(iso.x == Approx(499.5 + 60.0).margin(1e-9));
    CHECK(iso.y == Approx(399.5 - 30.0).margin(1e-9));
    CHECK(g.principalPointMm.x == Approx(12.0).margin(1e-12));
    CHECK(g.principalPointMm.y == Approx(-7.5).margin(1e-12));
  }
}

TEST_CASE("the isocenter projects to the detector centre; table offset and isocenter shift", "[geometry][carm]") {
  for (double a : {-120.0, 0.0, 37.0})
    for (double b : {-90.0, -10.0, 55.0, 90.0}) {
      CarmPose pose = testPose(a, b);
      pose.detectorRotationDeg = 15;
      const CarmGeometry g = geometryOf(pose);
      const Vec2 iso = project(g, {0, 0, 0}).pixel;
      CHECK(iso.x == Approx(499.5).margin(1e-9));
      CHECK(iso.y == Approx(399.5).margin(1e-9));
      CarmPose moved = pose;
      moved.tableOffsetMm = Vec3(5, -20, 33);
      moved.isocenterMm = Vec3(1, 2, 3);
      const CarmGeometry gm = geometryOf(moved);
      const Vec3 p(-35.5, 20, 42);
      // The C-arm sees patient point X at X + table offset - isocenter.
      const Vec2 expected = project(g, p + moved.tableOffsetMm - moved.isocenterMm).pixel;
      checkPixel(gm, p, expected.x, expected.y);
    }
}

TEST_CASE("ideal projection is the seed's equation 2 and the matrices compose", "[geometry][carm]") {
  const CarmGeometry g = geometryOf(testPose(-45, 60));
  const Mat4 eq2 = fromRowMajor({{{1200, 0, 0, 0}, {0, 1200, 0, 0}, {0, 0, 1, 0}, {0, 0, -1, 1200}}});
  CHECK(maxAbsDiff(g.projection, eq2) < 1e-12);
  CHECK(maxAbsDiff(g.pixelFromProjected * g.projection * g.detectorFromWorld, g.pixelFromWorld) < 1e-9);
  CHECK(orthonormalityError(g.detectorFromWorld) < 1e-15);
  CHECK(det3(g.detectorFromWorld) == Approx(1.0).margin(1e-14));
  // View: detector centre at the origin, source at (0, 0, SID) on +z.
  const Vec3 d = transformPoint(g.detectorFromWorld, g.detectorCenterWorld);
  const Vec3 s = transformPoint(g.detectorFromWorld, g.sourceWorld);
  CHECK(glm::length(d) < 1e-12);
  CHECK(glm::length(s - Vec3(0, 0, 1200)) < 1e-9);
  CHECK(g.magnificationAtIsocenter == Approx(1.5));
  CHECK(g.isocenterMmPerPx().x == Approx(0.2 / 1.5));
  CHECK(g.isocenterMmPerPx().y == Approx(0.25 / 1.5));
}

TEST_CASE("Vulkan clipFromWorld: NDC spans the detector edges, y down, depth 0 at near, 1 at far", "[geometry][carm]") {
  CarmPose pose = testPose(30, 20);
  pose.clipNearMm = 100;
  pose.clipFarMm = 1500;
  pose.principalPointOffsetMm = Vec2(3, 4);
  const CarmGeometry g = geometryOf(pose);
  for (const Vec3& p : kPoints) {
    const Vec4 c = g.clipFromWorld * Vec4(p, 1.0);
    const ProjectedPoint q = project(g, p);
    CHECK(c.w == Approx(q.depthMm));
    CHECK(c.x / c.w == Approx((2 * q.pixel.x + 1) / 1000.0 - 1).margin(1e-12));
    CHECK(c.y / c.w == Approx((2 * q.pixel.y + 1) / 800.0 - 1).margin(1e-12));
    CHECK(c.z / c.w == Approx(1500 * (q.depthMm - 100) / (q.depthMm * 1400)).margin(1e-12));
  }
  const Ray ray = pixelRay(g, {0, 0});
  const Vec3 nearPoint = ray.at(100 / glm::dot(ray.direction, -g.detectorNormalWorld));
  const Vec3 farPoint = ray.at(1500 / glm::dot(ray.direction, -g.detectorNormalWorld));
  const Vec4 cn = g.clipFromWorld * Vec4(nearPoint, 1), cf = g.clipFromWorld * Vec4(farPoint, 1);
  CHECK(cn.z / cn.w == Approx(0).margin(1e-12));
  CHECK(cf.z / cf.w == Approx(1).margin(1e-12));
  // Top-left pixel centre is half a pixel inside the NDC corner (-1, -1).
  CHECK(cn.x / cn.w == Approx(-1 + 1.0 / 1000).margin(1e-12));
  CHECK(cn.y / cn.w == Approx(-1 + 1.0 / 800).margin(1e-12));
}

TEST_CASE("pixel -> ray -> point -> pixel round trips to 1e-9 px", "[geometry][carm]") {
  CarmPose pose = testPose(-70, 35);
  pose.detectorRotationDeg = 12;
  pose.principalPointOffsetMm = Vec2(-4, 9);
  pose.tableOffsetMm = Vec3(10, 0, -40);
  const CarmGeometry g = geometryOf(pose);
  for (const Vec2 px : {Vec2(0, 0), Vec2(999, 799), Vec2(499.5, 399.5), Vec2(123.25, 700.75), Vec2(-50, 900)}) {
    const Ray ray = pixelRay(g, px);
    CHECK(glm::length(ray.direction) == Approx(1.0).margin(1e-15));
    CHECK(ray.originMm == g.sourceWorld);
    for (double t : {100.0, 800.0, 1150.0, 2000.0}) {
      const ProjectedPoint q = project(g, ray.at(t));
      CHECK(std::abs(q.pixel.x - px.x) < 1e-9);
      CHECK(std::abs(q.pixel.y - px.y) < 1e-9);
      CHECK(q.inFront());
    }
    const Vec3 onDetector = pixelToDetectorPointWorld(g, px);
    CHECK(std::abs(glm::dot(onDetector - g.detectorCenterWorld, g.detectorNormalWorld)) < 1e-9);
    CHECK(project(g, onDetector).depthMm == Approx(1200));
  }
  CHECK_FALSE(project(g, g.sourceWorld + 10.0 * g.detectorNormalWorld).inFront());  // behind the source
}

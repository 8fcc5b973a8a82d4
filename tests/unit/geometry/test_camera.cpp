// The camera interface (geometry/camera.h) against DESIGN.md's "Cameras" formulas written out
// here from the parameters: pinhole rays, the clip matrices of every camera landing a point at
// the pixel whose ray passes through it, the resampled ray grid of a target of another size or a
// tile, the orbit camera's placement, and the parameters each camera refuses.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "geometry/camera.h"
#include "geometry_test_util.h"

using namespace af;
using namespace af::geometry;
using namespace af::geometry::test;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

PinholeParams obliquePinhole() {
  PinholeParams p;
  p.eyeMm = {3.0, -40.0, 7.0};
  p.direction = {0.2, 1.0, -0.3};  // not unit: the camera normalises it
  p.up = {0.1, 0.0, 1.0};          // not perpendicular to the direction
  p.fovDeg = 50.0;
  p.width = 64;
  p.height = 48;
  p.nearMm = 0.5;
  return p;
}

template <typename T>
T created(Result<T> r) {
  INFO((r.ok() ? std::string() : r.error().message));
  REQUIRE(r.ok());
  return std::move(r).value();
}

double vecDiff(const Vec3& a, const Vec3& b) { return glm::length(a - b); }

// NDC of a world point (Vulkan: x right, y down, depth 0..1).
Vec3 ndcOf(const Mat4& clipFromWorld, const Vec3& x) {
  const Vec4 c = clipFromWorld * Vec4(x, 1.0);
  return Vec3(c) / c.w;
}

// Points on the ray of pixel (i, j) at forward depths near and far (measured from the camera's
// view point along forward()) project to NDC x = 2 (i + 1/2) / W - 1, y = 2 (j + 1/2) / H - 1
// and depth 0 and 1; a point half-way in depth stays on the pixel.
void checkClipMatchesRays(const Camera& cam, double nearMm, double farMm) {
  const Mat4 clip = cam.clipFromWorld(nearMm, farMm);
  const RayGrid g = cam.rayGrid();
  for (double i : {0.0, 5.0, 0.5 * (cam.width() - 1), double(cam.width() - 1), 17.25})
    for (double j : {0.0, 3.0, 0.5 * (cam.height() - 1), double(cam.height() - 1), 9.75}) {
      const Vec3 o = g.origin(i, j), d = glm::normalize(g.direction(i, j));
      // The forward depth of o + t d grows by d . forward per mm of t.
      const double o0 = glm::dot(o - cam.viewPoint(), cam.forward()), rate = glm::dot(d, cam.forward());
      INFO("pixel " << i << " " << j);
      for (auto [depth, ndcDepth] : {std::pair{nearMm, 0.0}, std::pair{farMm, 1.0}, std::pair{0.5 * (nearMm + farMm), -1.0}}) {
        const Vec3 ndc = ndcOf(clip, o + (depth - o0) / rate * d);
        CHECK(ndc.x == Approx(2.0 * (i + 0.5) / cam.width() - 1.0).margin(1e-9));
        CHECK(ndc.y == Approx(2.0 * (j + 0.5) / cam.height() - 1.0).margin(1e-9));
        if (ndcDepth >= 0.0) CHECK(ndc.z == Approx(ndcDepth).margin(1e-9));
      }
    }
}

}  // namespace

TEST_CASE("pinhole rays follow DESIGN.md: f = D/|D|, r = f x U, u = r x f, s = 2 tan(F/2)/H", "[geometry][camera]") {
  const PinholeParams p = obliquePinhole();
  const PinholeCamera cam = created(PinholeCamera::create(p));
  const Vec3 f = glm::normalize(p.direction);
  const Vec3 r = glm::normalize(glm::cross(f, p.up));
  const Vec3 u = glm::cross(r, f);
  const double s = 2.0 * std::tan(0.5 * p.fovDeg * kPi / 180.0) / p.height;
  CHECK(vecDiff(cam.forward(), f) < 1e-15);
  CHECK(vecDiff(cam.right(), r) < 1e-15);
  CHECK(vecDiff(cam.upVector(), u) < 1e-15);
  CHECK(cam.pixelSlope() == Approx(s).epsilon(1e-15));
  for (double i : {0.0, 1.0, 31.5, 40.25, 63.0})
    for (double j : {0.0, 7.0, 23.5, 47.0}) {
      const Vec3 d = glm::normalize(f + (i - 0.5 * (p.width - 1)) * s * r - (j - 0.5 * (p.height - 1)) * s * u);
      const Ray ray = cam.pixelRay({i, j});
      INFO("pixel " << i << " " << j);
      CHECK(vecDiff(ray.direction, d) < 1e-14);
      // RayGrid::ray starts the ray at the near distance along it; the grid's origin is the eye.
      CHECK(vecDiff(ray.originMm, p.eyeMm + p.nearMm * d) < 1e-12);
      CHECK(vecDiff(cam.rayGrid().origin(i, j), p.eyeMm) == 0.0);
    }
  // F spans the H rows edge to edge: the rays through the top edge of row 0 and the bottom edge
  // of row H-1 at the central column are F apart.
  const double ci = 0.5 * (p.width - 1);
  const Vec3 top = cam.pixelRay({ci, -0.5}).direction, bottom = cam.pixelRay({ci, p.height - 0.5}).direction;
  CHECK(std::acos(glm::dot(top, bottom)) * 180.0 / kPi == Approx(p.fovDeg).epsilon(1e-12));
}

TEST_CASE("clipFromWorld puts a point on the pixel whose ray passes through it, depth 0 at near and 1 at far",
          "[geometry][camera]") {
  SECTION("pinhole") { checkClipMatchesRays(created(PinholeCamera::create(obliquePinhole())), 0.5, 300.0); }
  SECTION("orthographic") {
    OrthographicParams o;
    o.centerMm = {10.0, 20.0, -5.0};
    o.direction = {-0.3, 0.8, 0.5};
    o.up = {0.0, 0.2, 1.0};
    o.pixelMm = 0.7;
    o.width = 40;
    o.height = 30;
    o.backMm = 500.0;
    const OrthographicCamera cam = created(OrthographicCamera::create(o));
    CHECK(vecDiff(cam.viewPoint(), o.centerMm - o.backMm * glm::normalize(o.direction)) < 1e-12);
    checkClipMatchesRays(cam, 100.0, 900.0);
  }
  SECTION("C-arm: rays of pixelRay and the geometry's own clip matrix at the pose's near/far") {
    CarmPose pose = testPose(25.0, -15.0);
    pose.detectorRotationDeg = 12.0;
    pose.principalPointOffsetMm = {3.0, -2.0};
    pose.clipNearMm = 80.0;
    pose.clipFarMm = 1500.0;
    const CarmGeometry g = geometryOf(pose);
    const CarmCamera cam(g);
    for (double i : {0.0, 123.5, 999.0})
      for (double j : {0.0, 400.25, 799.0}) {
        const Ray a = cam.pixelRay({i, j}), b = pixelRay(g, {i, j});
        CHECK(vecDiff(a.originMm, b.originMm) < 1e-12);
        CHECK(vecDiff(a.direction, b.direction) < 1e-14);
      }
    const Mat4 own = g.clipFromWorld, ours = cam.clipFromWorld(pose.clipNearMm, pose.clipFarMm);
    // Entries reach about 1e3 (mm offsets times 2 / (W pitch)): 1e-9 is a few hundred ulps.
    CHECK(maxAbsDiff(own, ours) < 1e-9);
    checkClipMatchesRays(cam, 200.0, 1300.0);
  }
}

TEST_CASE("a resampled ray grid samples the native grid at the target's pixel centres", "[geometry][camera]") {
  const PinholeCamera cam = created(PinholeCamera::create(obliquePinhole()));
  const RayGrid native = cam.rayGrid();
  // A target of half the size over the full view: native x = x0 - 1/2 + (a + 1/2) (W / (W/2))
  // = 2a + 1/2 (likewise y); so target pixel (0, 0) sits between native pixels 0 and 1.
  const RayGrid half = cam.rayGridForTarget(32, 24);
  for (double a : {0.0, 7.0, 31.0})
    for (double b : {0.0, 11.0, 23.0}) {
      CHECK(vecDiff(half.direction(a, b), native.direction(2 * a + 0.5, 2 * b + 0.5)) < 1e-14);
      CHECK(vecDiff(half.origin(a, b), native.origin(2 * a + 0.5, 2 * b + 0.5)) < 1e-12);
    }
  CHECK(half.nearMm == native.nearMm);
  // A tile of the native grid at native resolution: x = 16 - 1/2 + (a + 1/2) = 16 + a.
  const RayGrid tile = resampleRayGrid(native, {16.0, 8.0, 32.0, 24.0}, 32, 24);
  for (double a : {0.0, 5.0, 31.0})
    for (double b : {0.0, 13.0, 23.0}) CHECK(vecDiff(tile.direction(a, b), native.direction(16 + a, 8 + b)) < 1e-14);
  // The orthographic grid moves its origins, not its directions.
  OrthographicParams o;
  o.width = 20;
  o.height = 10;
  const OrthographicCamera ortho = created(OrthographicCamera::create(o));
  const RayGrid on = ortho.rayGrid(), oh = ortho.rayGridForTarget(10, 5);
  CHECK(vecDiff(oh.origin(3, 2), on.origin(6.5, 4.5)) < 1e-9);
  CHECK(vecDiff(oh.direction(3, 2), on.direction(0, 0)) == 0.0);
}

TEST_CASE("orbit camera: azimuth 0 is the anterior view (along -y, patient right on image left), 90 looks along +x, and the default distance fits the sphere",
          "[geometry][camera]") {
  OrbitParams p;
  p.centerMm = {5.0, -3.0, 12.0};
  p.fitRadiusMm = 80.0;
  p.fovDeg = 36.0;
  p.width = 60;
  p.height = 40;
  const auto front = created(makeOrbitCamera(p));
  CHECK(vecDiff(front->forward(), {0.0, -1.0, 0.0}) < 1e-15);
  const Ray central = front->pixelRay({29.5, 19.5});
  CHECK(vecDiff(central.direction, {0.0, -1.0, 0.0}) < 1e-15);
  // Radiological: the patient's right (+x) on the image's left (smaller i).
  CHECK(front->pixelRay({0.0, 19.5}).direction.x > 0.0);
  // Up +z: a pixel above the centre (smaller j) looks higher.
  CHECK(front->pixelRay({29.5, 0.0}).direction.z > 0.0);
  // The sphere of the fit radius is tangent to the view cone of half-angle F/2: at distance
  // R / sin(F/2) the ray through the top edge of the image passes the centre at exactly R.
  const double distance = p.fitRadiusMm / std::sin(0.5 * p.fovDeg * kPi / 180.0);
  CHECK(vecDiff(front->viewPoint(), p.centerMm + distance * Vec3(0, 1, 0)) < 1e-9);
  const Ray edge = front->pixelRay({29.5, -0.5});
  CHECK(glm::length(glm::cross(p.centerMm - front->viewPoint(), edge.direction)) == Approx(p.fitRadiusMm).epsilon(1e-12));

  p.azimuthDeg = 90.0;  // Rz(+90 deg) takes the eye direction +y to -x: the patient's left side
  const auto side = created(makeOrbitCamera(p));
  CHECK(vecDiff(side->forward(), {1.0, 0.0, 0.0}) < 1e-15);
  CHECK(vecDiff(side->viewPoint(), p.centerMm - distance * Vec3(1, 0, 0)) < 1e-9);

  // Elevation raises the eye towards +z (camera.h): eye direction (0, cos el, sin el), the
  // camera looking back down at the centre.
  p.azimuthDeg = 0.0;
  p.elevationDeg = 30.0;
  const auto tilted = created(makeOrbitCamera(p));
  CHECK(vecDiff(tilted->forward(), {0.0, -std::cos(kPi / 6.0), -std::sin(kPi / 6.0)}) < 1e-15);
  CHECK(vecDiff(tilted->viewPoint(), p.centerMm - distance * tilted->forward()) < 1e-9);
  p.elevationDeg = 0.0;

  p.orthographic = true;
  const auto ortho = created(makeOrbitCamera(p));
  CHECK(ortho->orthographic());
  // The diameter spans the shorter side (40 rows): pixel 2 R / 40 mm, the rays parallel.
  const RayGrid g = ortho->rayGrid();
  CHECK(glm::length(g.originDj) == Approx(2.0 * p.fitRadiusMm / 40.0).epsilon(1e-12));
  CHECK(vecDiff(glm::normalize(g.direction(0, 0)), glm::normalize(g.direction(59, 39))) == 0.0);
}

TEST_CASE("cameras refuse bad parameters and say which", "[geometry][camera]") {
  auto pinholeError = [](PinholeParams p) {
    auto c = PinholeCamera::create(p);
    return c.ok() ? std::string() : c.error().message;
  };
  PinholeParams p = obliquePinhole();
  CHECK(pinholeError(p).empty());
  SECTION("zero direction") {
    p.direction = Vec3(0.0);
    CHECK_THAT(pinholeError(p), Catch::Contains("direction must not be zero"));
  }
  SECTION("up parallel to the direction, or zero") {
    p.up = -3.0 * p.direction;
    CHECK_THAT(pinholeError(p), Catch::Contains("parallel"));
    p.up = Vec3(0.0);
    CHECK_THAT(pinholeError(p), Catch::Contains("up vector"));
  }
  SECTION("NaN eye or direction") {
    p.eyeMm.y = kNan;
    CHECK_THAT(pinholeError(p), Catch::Contains("eye must be finite"));
    p = obliquePinhole();
    p.direction.x = kNan;
    CHECK_THAT(pinholeError(p), Catch::Contains("finite"));
  }
  SECTION("field of view 0, 180 or NaN") {
    for (double fov : {0.0, 180.0, kNan}) {
      p.fovDeg = fov;
      CHECK_THAT(pinholeError(p), Catch::Contains("field of view") && Catch::Contains("[0.1, 170] deg"));
    }
  }
  SECTION("size 0 or 20000") {
    for (auto [w, h] : {std::pair{0, 48}, std::pair{64, 0}, std::pair{20000, 48}, std::pair{64, 20000}}) {
      p.width = w;
      p.height = h;
      CHECK_THAT(pinholeError(p), Catch::Contains("image") && Catch::Contains("outside the valid range [1, 16384] px"));
    }
  }
  SECTION("orthographic and orbit") {
    OrthographicParams o;
    o.pixelMm = 0.0;
    auto oc = OrthographicCamera::create(o);
    REQUIRE_FALSE(oc.ok());
    CHECK_THAT(oc.error().message, Catch::Contains("pixel size"));
    OrbitParams b;
    b.azimuthDeg = kNan;
    auto bc = makeOrbitCamera(b);
    REQUIRE_FALSE(bc.ok());
    CHECK_THAT(bc.error().message, Catch::Contains("azimuth_deg: nan is outside the valid range [-360, 360] deg"));
    b = OrbitParams{};
    b.elevationDeg = 90.0;
    REQUIRE_FALSE(makeOrbitCamera(b).ok());
    b = OrbitParams{};
    b.fovDeg = 180.0;
    REQUIRE_FALSE(makeOrbitCamera(b).ok());
  }
}

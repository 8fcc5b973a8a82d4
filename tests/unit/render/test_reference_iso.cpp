// Iso-surfaces by the reference on a sphere phantom: the hit distance (converged, and the GPU's
// bisection + secant), the shading at the hit and depth shading.
#include <catch2/catch.hpp>
#include <cmath>

#include "reference_test_util.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference;
using namespace af::render::reference::test;

namespace {

// 41^3 voxels of 0.5 mm, voxel (20, 20, 20) at the sphere's centre c = (10, -5, 3) mm, value
// R - |x - c| (a distance field, iso 0 on the sphere). On the grid lines through the centre the
// voxel values are R - 0.5 n, exact in float.
constexpr double kRadiusMm = 6.0;
const Vec3 kCentre(10.0, -5.0, 3.0);

Mat4 sphereGrid() { return glm::translate(Mat4(1.0), Vec3(0.0, -15.0, -7.0)) * glm::scale(Mat4(1.0), Vec3(0.5)); }

const Volume& sphere() {
  static const Volume v = makeVolume({41, 41, 41}, sphereGrid(), [](auto i, auto j, auto k) {
    return kRadiusMm - glm::length(transformPoint(sphereGrid(), Vec3(i, j, k)) - kCentre);
  });
  return v;
}

VolumeRenderSettings isoSettings(double stepMm) {
  VolumeRenderSettings s = settingsFor(CompositeMode::Iso, stepMm);
  s.isoValue = 0.0;
  return s;
}

// t of the hit, read back through the depth cue: strength 1 over [0, 1000] mm scales the shaded
// colour by 1 - t / 1000, and the same ray without depth shading gives the colour it scales.
double hitDistance(const VolumeRenderSettings& settings, const Vec3& eye, const Vec3& dir, bool converged) {
  ReferenceOptions o;
  o.convergedIso = converged;
  VolumeRenderSettings s = settings;
  s.depthShading = 0.0;
  const auto plain = castOne(sphere(), s, eye, dir, 0.0, o);
  s.depthShading = 1.0;
  s.depthNearMm = 0.0;
  s.depthFarMm = 1000.0;
  const auto cued = castOne(sphere(), s, eye, dir, 0.0, o);
  REQUIRE(plain[3] == 1.0);
  return 1000.0 * (1.0 - cued[0] / plain[0]);
}

}  // namespace

TEST_CASE("iso hit along a ray through the sphere's centre is |eye - c| - R", "[render][reference][iso]") {
  // On the grid line through the centre, trilinear reads are linear between voxel centres and the
  // field R - |x - c| is linear on each side of c: the crossing is exact, so both refinements
  // find it to rounding (the secant through a linear bracket is exact).
  const Vec3 eye = kCentre - Vec3(0.0, 30.0, 0.0);
  const VolumeRenderSettings s = isoSettings(0.3);
  // Reading t back through the depth cue costs 1000 x the colour's rounding: about 1e-12 mm.
  CHECK(hitDistance(s, eye, {0, 1, 0}, true) == Approx(30.0 - kRadiusMm).margin(1e-6));
  CHECK(hitDistance(s, eye, {0, 1, 0}, false) == Approx(30.0 - kRadiusMm).margin(s.stepMm / 64.0));
}

TEST_CASE("the GPU's bisection + secant lands within h / 2^steps of the converged hit", "[render][reference][iso]") {
  // Off the grid lines (oblique, cubic) the field along the ray is curved; 6 bisections leave a
  // bracket of h / 64 around the crossing and the secant stays inside it.
  VolumeRenderSettings s = isoSettings(0.4);
  s.interpolation = Interpolation::Cubic;
  s.bisectionSteps = 6;
  const Vec3 dir = glm::normalize(Vec3(0.3, 1.0, -0.45));
  const Vec3 eye = kCentre - 28.0 * dir;
  const double converged = hitDistance(s, eye, dir, true);
  const double gpu = hitDistance(s, eye, dir, false);
  CHECK(std::abs(gpu - converged) <= s.stepMm / 64.0);
  // The B-spline smooths the cone at the centre only: the sphere itself is within a voxel.
  CHECK(converged == Approx(28.0 - kRadiusMm).margin(0.25));
}

TEST_CASE("iso hit is shaded with the gradient there, then depth-shaded by t", "[render][reference][iso]") {
  VolumeRenderSettings s = isoSettings(0.3);
  s.depthShading = 0.5;
  s.depthNearMm = 0.0;
  s.depthFarMm = 48.0;
  const Vec3 eye = kCentre - Vec3(0.0, 30.0, 0.0);
  const auto c = castOne(sphere(), s, eye, {0, 1, 0});
  // At the hit y = c.y - 6 the central differences across the ray read mirror-image voxels
  // (gradient 0 there) and along it (R - 5.5) - (R - 6.5) over 2 voxels of 0.5 mm: 1 per mm
  // along +y. n = -gradient points back at the eye, so |n . l| = 1:
  // rgb = surface (ambient + diffuse) + specular, times 1 - 0.5 (24 / 48) = 0.75.
  const ShadingParams& p = s.shade;
  for (size_t ch = 0; ch < 3; ++ch)
    CHECK(c[ch] == Approx((s.surfaceRgb[ch] * (p.ambient + p.diffuse) + p.specular) * 0.75).margin(1e-9));
  CHECK(c[3] == 1.0);
  SECTION("a ray past the sphere shows the background with alpha 0") {
    s.background = {0.2, 0.3, 0.4};
    const auto miss = castOne(sphere(), s, eye + Vec3(8.0, 0.0, 0.0), {0, 1, 0});
    CHECK(miss == std::array<double, 4>{0.2, 0.3, 0.4, 0.0});
  }
}

TEST_CASE("the search between samples finds a surface the lattice steps over, at its exact crossing",
          "[render][reference][iso]") {
  // On the grid line through the centre the field is 6 - |y - c.y| (linear between voxel
  // centres, peak 6 at the centre voxel): iso 5.9 is a ball of radius 0.1 mm. From 29.5 mm away
  // at a 3 mm step the samples fall 2.5 mm before and 0.5 mm past the centre (3.5 and 5.5), so
  // the lattice misses it; the search hits it at 29.4 mm (a linear bracket: exact).
  VolumeRenderSettings s = isoSettings(3.0);
  s.isoValue = 5.9;
  const Vec3 eye = kCentre - Vec3(0.0, 29.5, 0.0);
  CHECK(castOne(sphere(), s, eye, {0, 1, 0})[3] == 0.0);
  s.isoRefineStepMm = 0.05;
  CHECK(hitDistance(s, eye, {0, 1, 0}, true) == Approx(29.4).margin(1e-6));
  // Coarser than the ball's chord (0.2 mm), halving stops before reaching it.
  s.isoRefineStepMm = 0.5;
  CHECK(castOne(sphere(), s, eye, {0, 1, 0})[3] == 0.0);
}

TEST_CASE("with the search, a ray entering inside the surface hits at its entry, not at the first sample",
          "[render][reference][iso]") {
  // A clip plane 3 mm before the centre (-y <= -(c.y - 3)) starts the ray inside the sphere
  // (field 3 there). The plain lattice at 0.4 mm hits at its first sample, t = 27.2; the search
  // counts the entry t = 27 as a point of its own.
  VolumeRenderSettings s = isoSettings(0.4);
  s.clipPlanes = {HalfSpace{Vec3(0.0, -1.0, 0.0), -(kCentre.y - 3.0)}};
  const Vec3 eye = kCentre - Vec3(0.0, 30.0, 0.0);
  CHECK(hitDistance(s, eye, {0, 1, 0}, true) == Approx(27.2).margin(1e-6));
  s.isoRefineStepMm = 0.05;
  CHECK(hitDistance(s, eye, {0, 1, 0}, true) == Approx(27.0).margin(1e-6));
}

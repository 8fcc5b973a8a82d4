// Direct volume rendering by the reference against closed forms: a homogeneous medium, the
// step independence of the optical depth, early termination, background, gradient opacity,
// pre-classification and pre-integration.
#include <catch2/catch.hpp>
#include <cmath>

#include "reference_test_util.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference;
using namespace af::render::reference::test;

namespace {

// 20 x 10 x 10 unit voxels from the origin: the grid's faces are x = -0.5 and 19.5, so a ray
// from x = -10.5 along +x enters at t = 10 and leaves at t = 30 (L = 20 mm), both exact.
const Vec3 kOrigin(-10.5, 4.0, 5.0), kAlongX(1.0, 0.0, 0.0);
constexpr double kTEnter = 10.0, kLength = 20.0;
const std::array<double, 3> kColour{0.8, 0.4, 0.2};

Volume constantVolume(double value) { return makeVolume({20, 10, 10}, unitGrid(), [=](auto, auto, auto) { return value; }); }

// rgba and the lattice sample count of one ray.
std::pair<std::array<double, 4>, int64_t> castCounted(const Volume& v, const VolumeRenderSettings& s,
                                                      const ReferenceOptions& o = {}) {
  auto caster = ReferenceRayCaster::create(v, s, o);
  INFO((caster.ok() ? std::string() : caster.error().message));
  REQUIRE(caster.ok());
  ReferenceStats stats;
  const auto c = caster->castRay(kOrigin, kAlongX, 0.0, &stats);
  return {c, stats.samples};
}

}  // namespace

TEST_CASE("DVR of a homogeneous medium: alpha = 1 - exp(-tau n h), colour = c alpha", "[render][reference][dvr]") {
  const double tau = 0.05;
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 0.5);
  s.transferFunction = constantTf(kColour, tau);
  // The lattice from t = 10 to 30 at h = 0.5 holds k = 20..60: 41 samples.
  const auto [c, n] = castCounted(constantVolume(7.0), s);
  CHECK(n == 41);
  // sum_k T_k alpha_k c = c (1 - T_n) telescopes; the rounding of 41 terms stays near 1e-15.
  const double alpha = 1.0 - std::exp(-tau * 41 * 0.5);
  CHECK(c[3] == Approx(alpha).margin(1e-12));
  for (size_t ch = 0; ch < 3; ++ch) CHECK(c[ch] == Approx(kColour[ch] * alpha).margin(1e-12));

  SECTION("shading leaves a zero gradient unshaded, and the background shows through T") {
    s.shading = true;
    s.background = {0.1, 0.2, 0.3};
    const auto [lit, m] = castCounted(constantVolume(7.0), s);
    for (size_t ch = 0; ch < 3; ++ch) CHECK(lit[ch] == Approx(kColour[ch] * alpha + (1.0 - alpha) * s.background[ch]).margin(1e-12));
    CHECK(lit[3] == Approx(alpha).margin(1e-12));
  }
  SECTION("a fine step tends to 1 - exp(-tau L)") {
    s.stepMm = 0.001;
    const auto [fine, m] = castCounted(constantVolume(7.0), s);
    // n h lies within [L - h, L + h] whatever the rounding of t / h at the ends, and
    // d alpha / d(optical depth) = exp(-depth) <= 1: |alpha - (1 - exp(-tau L))| <= tau h.
    CHECK(std::abs(fine[3] - (1.0 - std::exp(-tau * kLength))) <= tau * s.stepMm);
    CHECK(fine[3] == Approx(1.0 - std::exp(-tau * double(m) * s.stepMm)).margin(1e-12));
  }
}

TEST_CASE("DVR opacity composes to the same optical depth per sampled length at any step", "[render][reference][dvr]") {
  const double tau = 0.04;
  for (double h : {0.6, 0.2}) {
    VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, h);
    s.transferFunction = constantTf(kColour, tau);
    const auto [c, n] = castCounted(constantVolume(1.0), s);
    INFO("step " << h << " samples " << n);
    // -log(1 - alpha) / (n h) = tau; about n ulps of rounding in the accumulated depth.
    CHECK(-std::log1p(-c[3]) / (double(n) * h) == Approx(tau).epsilon(1e-12));
  }
}

TEST_CASE("DVR stops at the first sample where T falls below the termination transmittance", "[render][reference][dvr]") {
  const double tau = 0.05, h = 0.5;
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, h);
  s.transferFunction = constantTf(kColour, tau);
  s.earlyTerminationTransmittance = 0.5;
  // T after m samples is exp(-tau m h); the smallest m with T < 1/2 is floor(ln 2 / (tau h)) + 1.
  const int64_t m = int64_t(std::floor(std::log(2.0) / (tau * h))) + 1;
  const auto [c, n] = castCounted(constantVolume(7.0), s);
  CHECK(n == m);
  CHECK(c[3] == Approx(1.0 - std::exp(-tau * double(m) * h)).margin(1e-12));
}

TEST_CASE("gradient opacity scales tau by its factor at |gradient|", "[render][reference][dvr]") {
  const double tau = 0.05;
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 0.5);
  s.transferFunction = constantTf(kColour, tau);
  // A constant volume has gradient 0, below the first point: the first point's factor, 0.5.
  s.gradientOpacity = {{0.0, 0.5}, {1.0, 1.0}};
  const auto [c, n] = castCounted(constantVolume(3.0), s);
  CHECK(c[3] == Approx(1.0 - std::exp(-0.5 * tau * double(n) * 0.5)).margin(1e-12));
}

TEST_CASE("pre-classification equals post-classification where interpolation commutes with the function",
          "[render][reference][dvr]") {
  // An irregular volume; nearest reads one voxel, so classifying before or after is the same.
  const Volume v = makeVolume({20, 10, 10}, unitGrid(), [](auto i, auto j, auto k) { return double((i * 7 + j * 3 + k * 5) % 11); });
  auto tf = TransferFunction::create({{0.0, {1.0, 0.5, 0.0}, 0.0}, {10.0, {1.0, 0.5, 0.0}, 0.2}});
  REQUIRE(tf.ok());
  for (Interpolation interp : {Interpolation::Nearest, Interpolation::Linear}) {
    VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 0.37);
    s.transferFunction = tf.value();
    s.interpolation = interp;
    const auto [post, n] = castCounted(v, s);
    s.classification = Classification::Pre;
    const auto [pre, m] = castCounted(v, s);
    INFO(interpolationName(interp));
    // Linear: tau is affine in the value over [0, 10] and the colour constant, so the
    // interpolated (tau rgb, tau) is (rgb, 1) times the interpolated tau.
    for (size_t ch = 0; ch < 4; ++ch) CHECK(pre[ch] == Approx(post[ch]).margin(1e-12));
    CHECK(post[3] > 0.1);  // not vacuous
  }
}

TEST_CASE("pre-integrated DVR at a large step integrates what post-classification reaches at a tiny step",
          "[render][reference][dvr]") {
  // A ramp of 10 units per mm along x; the function has a spike 8 units (0.8 mm) wide, which a
  // 2 mm step of post-classification samples once, at 155, as if it were 2 mm thick.
  const Volume v = makeVolume({40, 6, 6}, unitGrid(), [](auto i, auto, auto) { return 10.0 * double(i); });
  auto tf = TransferFunction::create({{0.0, {0, 0, 0}, 0.0},
                                      {150.0, {1, 0, 0}, 0.0},
                                      {154.0, {1, 1, 0}, 1.2},
                                      {158.0, {0, 0, 1}, 0.0},
                                      {250.0, {0, 1, 1}, 0.0},
                                      {300.0, {0, 1, 0}, 0.3},
                                      {310.0, {0, 1, 0}, 0.0}});
  REQUIRE(tf.ok());
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 2.0);
  s.transferFunction = tf.value();
  // Keep the ray where trilinear reads are the exact ramp (between voxel centres 0 and 39), from
  // x = 3.5 to 33.5 (t = 14 to 44, lattice points of both steps), where the function is
  // transparent, so the two lattices' different end coverage adds nothing.
  s.clipPlanes = {{{-1.0, 0.0, 0.0}, -3.5}, {{1.0, 0.0, 0.0}, 33.5}};
  s.classification = Classification::Preintegrated;
  const auto [pre, n] = castCounted(v, s);
  s.classification = Classification::Post;
  const auto [coarse, nc] = castCounted(v, s);
  s.stepMm = 0.001;
  const auto [fine, m] = castCounted(v, s);
  // Post at h is a Riemann sum of a piecewise-linear tau(t), error O(h) ~ 1e-3 tau ~ 1e-4 at
  // most; the 256 midpoint sub-steps per segment are O((2 mm / 256)^2) per kink. 1e-3 holds both.
  for (size_t ch = 0; ch < 4; ++ch) CHECK(pre[ch] == Approx(fine[ch]).margin(1e-3));
  CHECK(fine[3] > 0.3);
  // The coarse post-classification mis-weighs the spike: the test has teeth.
  CHECK(std::abs(coarse[3] - fine[3]) > 0.05);
}

// The reference's scalar modes (MIP, MinIP, X-ray average and sum, CVP), the window and the
// clipping of rays by half-spaces and the near distance, against closed forms.
#include <catch2/catch.hpp>
#include <cmath>

#include "reference_test_util.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference;
using namespace af::render::reference::test;

namespace {

// One voxel of `spot` in a field of `rest`, at voxel (6, 4, 3) of 12 x 9 x 7 unit voxels.
Volume spotVolume(double spot, double rest) {
  return makeVolume({12, 9, 7}, unitGrid(), [=](auto i, auto j, auto k) { return i == 6 && j == 4 && k == 3 ? spot : rest; });
}

}  // namespace

TEST_CASE("MIP and MinIP of one voxel are its value on rays through its centre", "[render][reference][scalar]") {
  // From x = -2 along +x at h = 0.25 the voxel centre x = 6 is t = 8 = 32 h, a lattice point.
  VolumeRenderSettings s = settingsFor(CompositeMode::Mip, 0.25);
  s.windowLow = 0.0;
  s.windowHigh = 200.0;
  const Volume bright = spotVolume(100.0, 0.0);
  const auto c = castOne(bright, s, {-2.0, 4.0, 3.0}, {1, 0, 0});
  CHECK(c[3] == 100.0);
  CHECK(c[0] == Approx(0.5).margin(1e-15));  // (100 - 0) / (200 - 0)
  // Half a voxel off in y the trilinear maximum is the mean of the voxel and its neighbour.
  CHECK(castOne(bright, s, {-2.0, 4.5, 3.0}, {1, 0, 0})[3] == Approx(50.0).margin(1e-12));
  CHECK(castOne(bright, s, {-2.0, 6.0, 3.0}, {1, 0, 0})[3] == 0.0);

  s.mode = CompositeMode::MinIp;
  const Volume dark = spotVolume(0.0, 50.0);
  CHECK(castOne(dark, s, {-2.0, 4.0, 3.0}, {1, 0, 0})[3] == 0.0);
  CHECK(castOne(dark, s, {-2.0, 4.5, 3.0}, {1, 0, 0})[3] == Approx(25.0).margin(1e-12));
}

TEST_CASE("X-ray average of a linear ramp is the value at the middle of the sampled span", "[render][reference][scalar]") {
  const Vec3 slope(1.0, 2.0, 0.5);  // per voxel = per mm on the unit grid
  const Volume v = makeVolume({20, 20, 20}, unitGrid(), [&](auto i, auto j, auto k) { return glm::dot(slope, Vec3(i, j, k)); });
  VolumeRenderSettings s = settingsFor(CompositeMode::XrayAverage, 0.5);
  s.windowHigh = 100.0;
  // Clip to 2.3 <= x <= 15.1 so every sample lies between voxel centres (no edge clamping);
  // along the oblique ray y and z stay inside [4.8, 8.7] and [4.5, 7.2].
  s.clipPlanes = {{{-1.0, 0.0, 0.0}, -2.3}, {{1.0, 0.0, 0.0}, 15.1}};
  const Vec3 o(-10.5, 1.0, 2.0), d = glm::normalize(Vec3(1.0, 0.3, 0.2));
  const double h = s.stepMm;
  const double kFirst = std::ceil((2.3 - o.x) / d.x / h), kLast = std::floor((15.1 - o.x) / d.x / h);
  // The mean of a linear function over equally spaced points is its value at their middle.
  const Vec3 middle = o + 0.5 * (kFirst + kLast) * h * d;
  const auto c = castOne(v, s, o, d);
  CHECK(c[3] == Approx(glm::dot(slope, middle)).margin(1e-11));
  CHECK(c[0] == Approx(glm::dot(slope, middle) / 100.0).margin(1e-12));
}

TEST_CASE("X-ray sum of a constant mu is mu n h; half-spaces and the near distance clip without shifting the lattice",
          "[render][reference][scalar]") {
  // 20 unit voxels along x from the origin; from x = -10.5 the ray is inside for t in [10, 30].
  const Volume v = makeVolume({20, 10, 10}, unitGrid(), [](auto, auto, auto) { return 1000.0; });
  VolumeRenderSettings s = settingsFor(CompositeMode::XraySum, 0.5);
  s.attenuation = AttenuationMap::fromHounsfield(0.0193);  // mu = 0.0193 (1 + 1000 / 1000)
  s.windowLow = 0.0;
  s.windowHigh = 2.0;
  const double mu = 2.0 * 0.0193, h = 0.5;
  const Vec3 o(-10.5, 4.0, 5.0), d(1.0, 0.0, 0.0);
  // k = 20..60: 41 samples. Sums of 41 equal terms: rounding near 1e-16.
  const auto full = castOne(v, s, o, d);
  CHECK(full[3] == Approx(mu * 41 * h).margin(1e-12));
  CHECK(full[0] == Approx(1.0 - mu * 41 * h / 2.0).margin(1e-12));  // inverted grey
  SECTION("a half-space through the middle keeps k = 20..40") {
    s.clipPlanes = {{{1.0, 0.0, 0.0}, 9.5}};
    CHECK(castOne(v, s, o, d)[3] == Approx(mu * 21 * h).margin(1e-12));
    // The same half-space from the other side keeps k = 40..60.
    s.clipPlanes = {{{-1.0, 0.0, 0.0}, -9.5}};
    CHECK(castOne(v, s, o, d)[3] == Approx(mu * 21 * h).margin(1e-12));
  }
  SECTION("the near distance is a clip on the lattice anchored at the origin") {
    CHECK(castOne(v, s, o, d, 15.0)[3] == Approx(mu * 31 * h).margin(1e-12));  // k = 30..60
    CHECK(castOne(v, s, o, d, 15.2)[3] == Approx(mu * 30 * h).margin(1e-12));  // k = 31..60
  }
  SECTION("a ray that misses gives grey 0 and the miss value") {
    s.missValue = -7.0;
    const auto miss = castOne(v, s, {-10.5, 40.0, 5.0}, d);
    CHECK(miss == std::array<double, 4>{0.0, 0.0, 0.0, -7.0});
    s.clipPlanes = {{{1.0, 0.0, 0.0}, -20.0}};  // the whole grid clipped away
    CHECK(castOne(v, s, o, d)[3] == -7.0);
  }
}

TEST_CASE("CVP returns the first local maximum above the threshold, else the maximum", "[render][reference][scalar]") {
  // A profile along x with peaks of 60 at i = 8 and 90 at i = 20; constant across y and z, so a
  // ray along the middle row reads it exactly. From x = -5 at h = 1 the samples are the voxels.
  auto profile = [](int64_t i) {
    const double p1 = std::max(0.0, 60.0 - 15.0 * std::abs(double(i) - 8.0));
    const double p2 = std::max(0.0, 90.0 - 15.0 * std::abs(double(i) - 20.0));
    return std::max(p1, p2);
  };
  const Volume v = makeVolume({30, 3, 3}, unitGrid(), [&](auto i, auto, auto) { return profile(i); });
  VolumeRenderSettings s = settingsFor(CompositeMode::Cvp, 1.0);
  s.windowHigh = 100.0;
  const Vec3 o(-5.0, 1.0, 1.0), d(1.0, 0.0, 0.0);
  s.cvpThreshold = 50.0;
  CHECK(castOne(v, s, o, d)[3] == 60.0);
  s.cvpThreshold = 70.0;  // only the second peak reaches it
  CHECK(castOne(v, s, o, d)[3] == 90.0);
  s.cvpThreshold = 95.0;  // none does: the maximum
  CHECK(castOne(v, s, o, d)[3] == 90.0);
  s.stepMm = 0.25;  // between voxels the trilinear profile still peaks at the voxel centres
  s.cvpThreshold = 50.0;
  CHECK(castOne(v, s, o, d)[3] == 60.0);
  SECTION("a rise to the last sample makes it the answer (composite.glsl cvpEnd)") {
    const Volume rising = makeVolume({30, 3, 3}, unitGrid(), [](auto i, auto, auto) { return double(i); });
    s.stepMm = 1.0;
    s.cvpThreshold = 10.0;
    CHECK(castOne(rising, s, o, d)[3] == 29.0);
  }
}

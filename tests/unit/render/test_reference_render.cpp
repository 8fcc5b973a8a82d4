// The reference's image entry point: camera rays, independence from the thread count, the
// statistics, and the settings it refuses.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>

#include "reference_test_util.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference;
using namespace af::render::reference::test;

namespace {

// Two Gaussian blobs on an anisotropic grid: gradients everywhere, nothing symmetric.
Volume blobs() {
  const Mat4 grid = glm::scale(Mat4(1.0), Vec3(0.8, 0.9, 1.1));
  return makeVolume({24, 20, 16}, grid, [&](auto i, auto j, auto k) {
    const Vec3 x = transformPoint(grid, Vec3(i, j, k));
    return 100.0 * std::exp(-glm::dot(x - Vec3(8, 9, 8), x - Vec3(8, 9, 8)) / 20.0) +
           60.0 * std::exp(-glm::dot(x - Vec3(13, 8, 10), x - Vec3(13, 8, 10)) / 8.0);
  });
}

geometry::PinholeCamera pinhole() {
  geometry::PinholeParams p;
  p.eyeMm = {9.0, -30.0, 12.0};
  p.direction = Vec3(0.1, 1.0, -0.2);
  p.fovDeg = 40.0;
  p.width = 31;
  p.height = 27;
  auto cam = geometry::PinholeCamera::create(p);
  REQUIRE(cam.ok());
  return cam.value();
}

std::string refusal(const Volume& v, const VolumeRenderSettings& s, const ReferenceOptions& o = {}) {
  auto r = ReferenceRayCaster::create(v, s, o);
  return r.ok() ? std::string() : r.error().message;
}

}  // namespace

TEST_CASE("reference images do not depend on the thread count", "[render][reference]") {
  const Volume v = blobs();
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 0.3);
  auto tf = TransferFunction::create({{10.0, {1.0, 0.8, 0.6}, 0.0}, {60.0, {0.9, 0.3, 0.2}, 0.4}, {100.0, {1, 1, 1}, 1.0}});
  REQUIRE(tf.ok());
  s.transferFunction = tf.value();
  s.shading = true;
  s.interpolation = Interpolation::Cubic;
  s.gradient = GradientOperator::Sobel;
  s.earlyTerminationTransmittance = 1.0 / 256.0;
  ReferenceOptions one, three;
  one.threads = 1;
  three.threads = 3;
  ReferenceStats statsOne, statsThree;
  // 40 x 30 resamples the 31 x 27 camera: the target grid, not the native one, is rendered.
  auto a = referenceVolumeRender(v, pinhole(), s, 40, 30, one, &statsOne);
  auto b = referenceVolumeRender(v, pinhole(), s, 40, 30, three, &statsThree);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(a->pixels.size() == size_t(40 * 30 * 4));
  CHECK(std::memcmp(a->pixels.data(), b->pixels.data(), a->pixels.size() * sizeof(float)) == 0);
  CHECK(statsOne.samples == statsThree.samples);
  CHECK(statsOne.raysHit == statsThree.raysHit);
  CHECK(statsOne.raysHit > 600);
  float maxAlpha = 0.0f;
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 40; ++i) maxAlpha = std::max(maxAlpha, a->at(i, j, 3));
  CHECK(maxAlpha > 0.5f);
}

TEST_CASE("reference image pixels are the camera's rays: an orthographic MIP of one voxel", "[render][reference]") {
  const Volume v = makeVolume({12, 9, 7}, unitGrid(), [](auto i, auto j, auto k) { return i == 6 && j == 4 && k == 3 ? 100.0 : 0.0; });
  geometry::OrthographicParams p;
  p.centerMm = {6.0, 4.0, 3.0};
  p.direction = {1.0, 0.0, 0.0};
  p.pixelMm = 1.0;
  p.width = 9;  // r = f x up = -y: the 9 columns are y = 8 .. 0, the 7 rows z = 6 .. 0
  p.height = 7;
  auto cam = geometry::OrthographicCamera::create(p);
  REQUIRE(cam.ok());
  VolumeRenderSettings s = settingsFor(CompositeMode::Mip, 0.25);
  s.windowHigh = 100.0;
  ReferenceStats stats;
  auto img = referenceVolumeRender(v, cam.value(), s, 9, 7, {}, &stats);
  REQUIRE(img.ok());
  CHECK(img->at(4, 3, 3) == 100.0f);
  CHECK(img->at(4, 3, 0) == 1.0f);
  CHECK(img->at(3, 3, 3) == 0.0f);
  CHECK(img->at(4, 2, 3) == 0.0f);
  // Rays start 1e4 mm behind the centre: the grid's x faces -0.5 and 11.5 are t = 9993.5 and
  // 10005.5, lattice k = 39974 .. 40022 at h = 0.25, 49 samples on each of the 63 rays.
  CHECK(stats.raysHit == 63);
  CHECK(stats.samples == 63 * 49);
}

TEST_CASE("camera rays keep the lattice at the eye and use the near distance as a clip", "[render][reference]") {
  // 20 unit voxels along x (faces -0.5 and 19.5); the eye inside at x = 4.3 looking along +x.
  const Volume v = makeVolume({20, 10, 10}, unitGrid(), [](auto, auto, auto) { return 0.0; });
  geometry::PinholeParams p;
  p.eyeMm = {4.3, 4.0, 5.0};
  p.direction = {1.0, 0.0, 0.0};
  p.width = 5;
  p.height = 5;
  p.nearMm = 5.2;
  auto cam = geometry::PinholeCamera::create(p);
  REQUIRE(cam.ok());
  VolumeRenderSettings s = settingsFor(CompositeMode::XraySum, 0.5);
  s.attenuation = {0.0, 0.01};  // mu = 0.01 per mm everywhere
  s.windowHigh = 10.0;
  auto img = referenceVolumeRender(v, cam.value(), s, 5, 5);
  REQUIRE(img.ok());
  // The central ray is inside for t in [5.2, 15.2]: k h with k = 11..30, 20 samples. A lattice
  // anchored at the advanced origin (t = 5.2 + 0.5 m) would hold 21.
  CHECK(img->at(2, 2, 3) == Approx(0.01 * 20 * 0.5).epsilon(1e-6));  // float image
}

TEST_CASE("the reference refuses settings it cannot define, with the reason", "[render][reference]") {
  const Volume v = blobs();
  VolumeRenderSettings s = settingsFor(CompositeMode::Dvr, 0.5);
  CHECK(refusal(v, s).empty());
  SECTION("cubic with pre-classification") {
    s.classification = Classification::Pre;
    s.interpolation = Interpolation::Cubic;
    CHECK_THAT(refusal(v, s), Catch::Contains("cubic"));
    s.mode = CompositeMode::Mip;  // classification does not apply to scalar modes
    CHECK(refusal(v, s).empty());
  }
  SECTION("a step that is not positive") {
    for (double step : {0.0, -0.5, std::numeric_limits<double>::quiet_NaN()}) {
      s.stepMm = step;
      CHECK_THAT(refusal(v, s), Catch::Contains("step"));
    }
  }
  SECTION("a NaN window") {
    s.windowLow = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(refusal(v, s), Catch::Contains("window"));
  }
  SECTION("gradient opacity with pre-integration") {
    s.classification = Classification::Preintegrated;
    s.gradientOpacity = {{0.0, 0.0}, {5.0, 1.0}};
    CHECK_THAT(refusal(v, s), Catch::Contains("post-classification"));
  }
  SECTION("no pre-integration sub-steps") {
    ReferenceOptions o;
    o.preintegrationSubsteps = 0;
    CHECK_THAT(refusal(v, s, o), Catch::Contains("sub-steps"));
  }
  SECTION("an image size outside 1..16384") {
    for (auto [w, h] : {std::pair{0, 10}, std::pair{10, 20000}}) {
      auto img = referenceVolumeRender(v, pinhole(), s, w, h);
      REQUIRE_FALSE(img.ok());
      CHECK_THAT(img.error().message, Catch::Contains("size"));
    }
  }
  SECTION("a ray direction that is not unit") {
    auto r = referenceRay(v, {0, 0, 0}, {0, 2, 0}, 0.0, s);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("unit direction"));
  }
}

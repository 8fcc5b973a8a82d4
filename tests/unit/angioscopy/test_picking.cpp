// Picking and rulers (seed 002) on an analytic blurred tube: the accumulated-opacity pick from
// inside the lumen returns the wall (the half-maximum radius) within half a voxel, with the
// explicit wall function and with the automatic angioscopy preset; a ruler across the tube
// measures its diameter within 2 %; dragged ends stay on the wall; bad settings are refused.
#include <catch2/catch.hpp>

#include <cmath>

#include "angioscopy/angioscopy_preset.h"
#include "angioscopy/picking.h"
#include "angioscopy/ruler.h"
#include "tube_wall.h"

using namespace af;
using namespace af::angioscopy;

namespace {

// Distance of a point from the tube's axis (the world x axis).
double radial(const Vec3& p) { return std::hypot(p.y, p.z); }

}  // namespace

TEST_CASE("a pick from inside the lumen stops at the wall within half a voxel", "[angioscopy][pick]") {
  const test::TubeSpec spec;
  const Volume tube = test::makeTubeVolume(spec);
  for (const bool preset : {false, true}) {
    render::TransferFunction tf = test::tubeWallFunction(spec.contrast, 20.0);
    if (preset) tf = angioscopyTransferPreset(tube).value().transferFunction;
    const OpacityField field = OpacityField::create(tube, tf).value();
    PickSettings s;
    s.opacityThreshold = preset ? 0.3 : 0.5;
    double worst = 0.0;
    for (int a = 0; a < 24; ++a) {
      const double angle = 2.0 * M_PI * a / 24.0, tilt = 0.3 * std::sin(3.0 * a);
      const Vec3 origin(1.5 * std::sin(a), 0.4 * std::cos(a), -0.3);
      const Vec3 dir(tilt, std::cos(angle), std::sin(angle));
      const PickResult r = pickAlongRay(field, origin, dir, 0.0, s).value();
      REQUIRE(r.hit);
      worst = std::max(worst, std::abs(radial(r.pointMm) - spec.radiusMm));
      CHECK(r.distanceMm == Approx(glm::length(r.pointMm - origin)).margin(1e-9));
      CHECK(glm::dot(r.normal, dir) < 0.0);  // faces the ray
    }
    INFO((preset ? "angioscopy preset" : "wall function") << ": worst radial error " << worst << " mm");
    CHECK(worst <= 0.5 * spec.spacingMm);
  }
}

TEST_CASE("samples below the sample threshold count as zero, and a clear ray misses", "[angioscopy][pick]") {
  const test::TubeSpec spec;
  const Volume tube = test::makeTubeVolume(spec);
  // A faint haze (tau 0.02 per mm) in the lumen: with a high threshold, a long ray along the axis
  // would pass 0.5 accumulated opacity in the haze; counting its samples as zero it does not.
  const render::TransferFunction haze =
      render::TransferFunction::create({{0.0, {1, 1, 1}, 20.0}, {160.0, {1, 1, 1}, 20.0}, {240.0, {1, 1, 1}, 0.02},
                                        {400.0, {1, 1, 1}, 0.02}})
          .value();
  const OpacityField field = OpacityField::create(tube, haze).value();
  PickSettings s;
  s.opacityThreshold = 0.3;
  const Vec3 origin(-19.0, 0.0, 0.0), axis(1.0, 0.0, 0.0);
  const PickResult stopped = pickAlongRay(field, origin, axis, 0.0, s).value();
  CHECK(stopped.hit);  // the haze alone reaches 0.3 after about 18 mm
  CHECK(radial(stopped.pointMm) < 0.5);
  s.sampleOpacityThreshold = 0.01;  // a haze sample has opacity 1 - exp(-0.02 h) < 0.01
  const PickResult through = pickAlongRay(field, origin, axis, 0.0, s).value();
  CHECK_FALSE(through.hit);
  CHECK(through.accumulatedOpacity == 0.0);
}

TEST_CASE("a ruler across the tube measures its diameter within 2 %, and its ends follow the wall", "[angioscopy][ruler]") {
  // The accumulated-opacity pick lies about ln(1 / (1 - T)) / tau beyond where the wall's opacity
  // starts (picking.h): with the preset, a threshold of 0.3 lands within 0.01 mm of the
  // half-maximum wall for these oblique rays and 0.1 mm beyond it at normal incidence (0.5: 0.07
  // and 0.23 mm).
  for (const double radius : {1.0, 1.5, 2.5, 4.0}) {
    test::TubeSpec spec;
    spec.radiusMm = radius;
    const Volume tube = test::makeTubeVolume(spec);
    const OpacityField field = OpacityField::create(tube, angioscopyTransferPreset(tube).value().transferFunction).value();
    // An endoscopic camera on the axis looking along it: the pixels left and right of the
    // centre on the middle row see opposite walls at the same depth.
    geometry::PinholeParams p;
    p.eyeMm = Vec3(-15.0, 0.0, 0.0);
    p.direction = Vec3(1.0, 0.0, 0.0);
    p.up = Vec3(0.0, 0.0, 1.0);
    p.fovDeg = 60.0;
    p.width = 129;
    p.height = 129;
    const geometry::PinholeCamera camera = geometry::PinholeCamera::create(p).value();
    PickSettings s;
    s.opacityThreshold = 0.3;
    Ruler ruler = Ruler::fromPixels(field, s, camera, {10.0, 64.0}, {118.0, 64.0}).value();
    INFO("radius " << radius << ": ruler " << ruler.lengthMm() << " mm");
    CHECK(ruler.lengthMm() == Approx(2.0 * radius).epsilon(0.02));
    // Drag one end around the wall: it stays on the wall.
    for (int i = 0; i < 12; ++i) {
      const double a = 2.0 * M_PI * i / 12.0;
      REQUIRE(ruler.dragToPixel(field, 1, camera, {64.0 + 50.0 * std::cos(a), 64.0 + 50.0 * std::sin(a)}).ok());
      CHECK(std::abs(radial(ruler.end(1).pick.pointMm) - radius) <= 0.5 * spec.spacingMm);
    }
    // Dragged to the centre pixel, the ray runs down the lumen and out of the volume: the end
    // stays where it was and the error says so.
    const Vec3 before = ruler.end(1).pick.pointMm;
    const Status missed = ruler.dragToPixel(field, 1, camera, {64.0, 64.0});
    CHECK_FALSE(missed.ok());
    CHECK(ruler.end(1).pick.pointMm == before);
  }
}

TEST_CASE("pick settings and rays are checked", "[angioscopy][pick]") {
  const Volume tube = test::makeTubeVolume({});
  const OpacityField field = OpacityField::create(tube, test::tubeWallFunction(400.0, 10.0)).value();
  for (double t : {0.0, 1.0, -0.1, std::nan("")}) {
    PickSettings s;
    s.opacityThreshold = t;
    CHECK_FALSE(pickAlongRay(field, Vec3(0.0), Vec3(0, 1, 0), 0.0, s).ok());
  }
  PickSettings s;
  s.sampleOpacityThreshold = 1.0;
  CHECK_FALSE(pickAlongRay(field, Vec3(0.0), Vec3(0, 1, 0), 0.0, s).ok());
  CHECK_FALSE(pickAlongRay(field, Vec3(0.0), Vec3(0.0), 0.0, {}).ok());
  CHECK_FALSE(pickAlongRay(field, Vec3(std::nan("")), Vec3(0, 1, 0), 0.0, {}).ok());
  // A ray that misses the grid is no hit, not an error.
  const PickResult away = pickAlongRay(field, Vec3(0.0, 100.0, 0.0), Vec3(0, 1, 0), 0.0, {}).value();
  CHECK_FALSE(away.hit);
}

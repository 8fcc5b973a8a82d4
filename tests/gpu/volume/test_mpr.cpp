// MPR: the standard planes' radiological axes, exact values of a linear field on any plane
// (trilinear reproduces it), thick slabs (maximum, minimum and mean of a linear field across
// the slab are its values at the far face, the near face and the plane), and the shared cursor.
#include <catch2/catch.hpp>

#include <cmath>

#include "gpu/gpu_fixture.h"
#include "gpu/volume/volume_test_data.h"
#include "render/volume/mpr.h"

using namespace af;
using render::MprOrientation;

namespace {
std::unique_ptr<render::VolumeRenderer> rendererFor(const Volume& v) {
  auto r = render::VolumeRenderer::create(test::gpu());
  REQUIRE(r.ok());
  REQUIRE((*r)->setVolume(v).ok());
  return std::move(r).value();
}
}  // namespace

TEST_CASE("standard MPR planes follow the radiological convention", "[gpu][volume][mpr]") {
  const Volume v = test::makeLinearVolume({1.0, 2.0, 3.0}, 0.0, 16);
  const Vec3 c = v.centerWorld();
  struct Expect {
    MprOrientation o;
    Vec3 right, down;
  };
  for (const Expect& e : {Expect{MprOrientation::Axial, {-1, 0, 0}, {0, -1, 0}},
                          Expect{MprOrientation::Coronal, {-1, 0, 0}, {0, 0, -1}},
                          Expect{MprOrientation::Sagittal, {0, -1, 0}, {0, 0, -1}}}) {
    const render::MprView view = render::standardMprView(e.o, c, v, 0.5, 20, 10).value();
    // One pixel right / down moves by pixelMm along the expected patient axis.
    const Vec2 p0 = render::mprPixelOf(view, c), pr = render::mprPixelOf(view, c + 0.5 * e.right),
               pd = render::mprPixelOf(view, c + 0.5 * e.down);
    CHECK(p0.x == Approx(9.5));
    CHECK(p0.y == Approx(4.5));
    CHECK(pr.x - p0.x == Approx(1.0));
    CHECK(pr.y - p0.y == Approx(0.0).margin(1e-12));
    CHECK(pd.y - p0.y == Approx(1.0));
    CHECK(pd.x - p0.x == Approx(0.0).margin(1e-12));
  }
  CHECK_FALSE(render::standardMprView(MprOrientation::Oblique, c, v).ok());
}

TEST_CASE("MPR of a linear field is exact on any plane, and thick slabs take its extremes and mean",
          "[gpu][volume][mpr]") {
  AF_REQUIRE_GPU();
  const Vec3 g(1.5, -2.0, 0.75);
  const Volume v = test::makeLinearVolume(g, 100.0, 32);
  auto renderer = rendererFor(v);
  render::MprView view;
  view.cursorMm = v.centerWorld() + Vec3(1.3, -0.7, 0.4);
  view.normal = {0.3, -0.2, 0.93};
  view.up = {0.1, 1.0, 0.0};
  view.pixelMm = 0.4;
  view.width = 24;
  view.height = 20;  // a 10 mm x 8 mm patch, inside the 32-voxel grid
  const auto field = [&](const Vec3& p) { return glm::dot(g, p) + 100.0; };
  const Vec3 n = glm::normalize(view.normal);
  for (double thickness : {0.0, 6.0})
    for (ProjectionMode slab : {ProjectionMode::Maximum, ProjectionMode::Minimum, ProjectionMode::Mean}) {
      view.thicknessMm = thickness;
      view.slab = slab;
      view.stepMm = 0.25;
      auto image = render::renderMpr(*renderer, v, view);
      REQUIRE(image.ok());
      double worst = 0.0;
      for (int y = 0; y < view.height; ++y)
        for (int x = 0; x < view.width; ++x) {
          const Vec3 p = image->originMm + double(x) * image->duMm + double(y) * image->dvMm;
          // The slab's samples lie on the lattice across it: for a field linear along n they run
          // from the first to the last lattice point within +-thickness/2 (within one step).
          double expected = field(p);
          const double dn = glm::dot(g, n);
          if (thickness > 0.0 && slab != ProjectionMode::Mean) {
            const double reach = 0.5 * thickness;
            const bool far = (slab == ProjectionMode::Maximum) == (dn > 0.0);
            expected = field(p + (far ? reach : -reach) * n);
          }
          const double tolerance = thickness > 0.0 && slab != ProjectionMode::Mean ? std::abs(dn) * view.stepMm + 1e-2 : 2e-2;
          worst = std::max(worst, std::abs(image->values.at(x, y) - expected) - tolerance);
        }
      INFO("thickness " << thickness << " slab " << int(slab) << ": worst excess over the tolerance " << worst);
      CHECK(worst <= 0.0);
      CHECK(image->cursorPx.x == Approx(11.5));
      CHECK(image->cursorPx.y == Approx(9.5));
      // Pixel spacing as asked, along the plane.
      CHECK(glm::length(image->duMm) == Approx(0.4));
      CHECK(std::abs(glm::dot(image->duMm, n)) < 1e-12);
    }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the three standard planes through a cursor meet at it", "[gpu][volume][mpr]") {
  AF_REQUIRE_GPU();
  // A single bright voxel at the cursor shows at the cursor pixel of every plane.
  Volume v = Volume::create({33, 33, 33}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel({0.8, 0.8, 1.2}, {-12.8, -12.8, -19.2})).value();
  v.setStored(v.index(20, 11, 17), 1000.0);
  const Vec3 cursor = transformPoint(v.worldFromVoxel(), Vec3(20, 11, 17));
  auto renderer = rendererFor(v);
  for (MprOrientation o : {MprOrientation::Axial, MprOrientation::Coronal, MprOrientation::Sagittal}) {
    const render::MprView view = render::standardMprView(o, cursor, v, 0.4, 31, 31).value();
    auto image = render::renderMpr(*renderer, v, view);
    REQUIRE(image.ok());
    int bx = 0, by = 0;
    for (int y = 0; y < 31; ++y)
      for (int x = 0; x < 31; ++x)
        if (image->values.at(x, y) > image->values.at(bx, by)) bx = x, by = y;
    INFO(render::mprOrientationName(o) << ": brightest at " << bx << ", " << by);
    CHECK(bx == 15);
    CHECK(by == 15);
    CHECK(image->values.at(15, 15) == Approx(1000.0).epsilon(1e-3));
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

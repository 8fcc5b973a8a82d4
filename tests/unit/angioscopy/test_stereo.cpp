// Stereo pairs: the eyes differ only by the eye offset (same forward, up, field of view and
// image plane orientation; origins e apart along the right vector), a point at the convergence
// distance falls on the same pixel in both eyes, nearer points have crossed (negative) parallax
// and farther ones uncrossed; the clip matrices of the shifted eyes agree with their rays; the
// compositions put the eyes where they belong.
#include <catch2/catch.hpp>

#include <cmath>

#include "angioscopy/stereo.h"

using namespace af;
using namespace af::angioscopy;

namespace {

geometry::PinholeParams centreParams() {
  geometry::PinholeParams p;
  p.eyeMm = Vec3(3.0, -2.0, 1.0);
  p.direction = Vec3(0.2, 1.0, -0.1);
  p.up = Vec3(0.0, 0.1, 1.0);
  p.fovDeg = 70.0;
  p.width = 160;
  p.height = 120;
  return p;
}

// The pixel where a world point projects in a camera (through its clip matrix).
Vec2 projectPixel(const geometry::PinholeCamera& c, const Vec3& x) {
  const Vec4 clip = c.clipFromWorld(0.1, 1000.0) * Vec4(x, 1.0);
  const double ndcX = clip.x / clip.w, ndcY = clip.y / clip.w;
  return {(ndcX + 1.0) * 0.5 * c.width() - 0.5, (ndcY + 1.0) * 0.5 * c.height() - 0.5};
}

// The pixel where a point projects, from the ray grid (solving origin + t dir(i, j) = x).
Vec2 rayPixel(const geometry::PinholeCamera& c, const Vec3& x) {
  const geometry::RayGrid g = c.rayGrid();
  const Vec3 d = x - g.origin00;
  // d = t (D00 + i Di + j Dj): with D00 = f - a r + b u, Di = s r, Dj = -s u (orthonormal f, r, u).
  const double t = glm::dot(d, c.forward()) / glm::dot(g.direction00, c.forward());
  const Vec3 q = d / t - g.direction00;
  return {glm::dot(q, g.directionDi) / glm::dot(g.directionDi, g.directionDi),
          glm::dot(q, g.directionDj) / glm::dot(g.directionDj, g.directionDj)};
}

}  // namespace

TEST_CASE("stereo eyes differ only by the eye offset and converge at the convergence distance", "[angioscopy][stereo]") {
  const geometry::PinholeParams centre = centreParams();
  const StereoParams st{3.0, 25.0};
  const StereoPair pair = makeStereoPair(centre, st).value();
  const auto c = geometry::PinholeCamera::create(centre).value();
  const auto l = geometry::PinholeCamera::create(pair.left).value();
  const auto r = geometry::PinholeCamera::create(pair.right).value();
  CHECK(glm::length(l.forward() - c.forward()) < 1e-12);
  CHECK(glm::length(r.upVector() - c.upVector()) < 1e-12);
  CHECK(l.pixelSlope() == r.pixelSlope());
  CHECK(glm::length((r.viewPoint() - l.viewPoint()) - st.eyeSeparationMm * c.right()) < 1e-12);
  CHECK(glm::length(0.5 * (r.viewPoint() + l.viewPoint()) - c.viewPoint()) < 1e-12);
  // Pixel steps are the same vectors in both eyes.
  CHECK(glm::length(l.rayGrid().directionDi - r.rayGrid().directionDi) < 1e-15);
  CHECK(glm::length(l.rayGrid().directionDj - r.rayGrid().directionDj) < 1e-15);
  for (const Vec2 pixel : {Vec2(10.5, 20.0), Vec2(80.0, 60.0), Vec2(150.0, 110.0)}) {
    const Vec3 onPlane = c.viewPoint() + st.convergenceMm / glm::dot(c.rayGrid().direction(pixel.x, pixel.y), c.forward()) *
                                             c.rayGrid().direction(pixel.x, pixel.y);
    // Zero parallax on the convergence plane: the same pixel in both eyes (and the centre's).
    for (const auto* eye : {&l, &r}) {
      const Vec2 p = rayPixel(*eye, onPlane);
      CHECK(p.x == Approx(pixel.x).margin(1e-9));
      CHECK(p.y == Approx(pixel.y).margin(1e-9));
      const Vec2 q = projectPixel(*eye, onPlane);  // the clip matrix agrees with the rays
      CHECK(q.x == Approx(pixel.x).margin(1e-6));
      CHECK(q.y == Approx(pixel.y).margin(1e-6));
    }
    // Nearer: crossed parallax (right eye's image left of the left eye's); farther: uncrossed.
    const Vec3 nearer = c.viewPoint() + 0.5 * (onPlane - c.viewPoint());
    const Vec3 farther = c.viewPoint() + 2.0 * (onPlane - c.viewPoint());
    CHECK(rayPixel(r, nearer).x < rayPixel(l, nearer).x);
    CHECK(rayPixel(r, farther).x > rayPixel(l, farther).x);
    CHECK(rayPixel(r, nearer).y == Approx(rayPixel(l, nearer).y).margin(1e-9));  // no vertical parallax
  }
}

TEST_CASE("stereo compositions", "[angioscopy][stereo]") {
  Image left(4, 3, 4), right(4, 3, 4);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      left.at(x, y, 0) = 1.0f;   // red
      right.at(x, y, 2) = 1.0f;  // blue
      left.at(x, y, 3) = right.at(x, y, 3) = 1.0f;
    }
  const Image sbs = composeStereo(left, right, StereoLayout::SideBySide).value();
  CHECK(sbs.width == 8);
  CHECK(sbs.at(1, 1, 0) == 1.0f);
  CHECK(sbs.at(5, 1, 2) == 1.0f);
  CHECK(sbs.at(5, 1, 0) == 0.0f);
  const Image ana = composeStereo(left, right, StereoLayout::Anaglyph).value();
  CHECK(ana.at(2, 2, 0) == Approx(0.2126));  // red: the left eye's luminance
  CHECK(ana.at(2, 2, 1) == Approx(0.0722));  // green and blue: the right eye's
  CHECK(ana.at(2, 2, 2) == Approx(0.0722));
  CHECK_FALSE(composeStereo(left, Image(3, 3, 4), StereoLayout::Anaglyph).ok());
  CHECK_FALSE(stereoLayoutFromName("interlaced").ok());
  CHECK_FALSE(makeStereoPair(centreParams(), {0.0, 20.0}).ok());
  CHECK_FALSE(makeStereoPair(centreParams(), {2.0, std::nan("")}).ok());
}

// The motion check's image operations against closed forms (motion/image_gradients.h).
#include <catch2/catch.hpp>

#include <cmath>

#include "motion/image_gradients.h"

using namespace af;
using namespace af::motion;

namespace {

Image ramp(int w, int h, double a, double b, double c) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.at(x, y) = float(a * x + b * y + c);
  return im;
}

Image blob(int w, int h, double cx, double cy, double sigma) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.at(x, y) = float(std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sigma * sigma)));
  return im;
}

}  // namespace

TEST_CASE("motion: block averages and masks") {
  const Image r = ramp(8, 4, 1.0, 10.0, 0.0);
  const Image b = blockAverage(r, 2);
  REQUIRE(b.width == 4);
  REQUIRE(b.height == 2);
  // Mean of a 2 x 2 block of a linear ramp = the ramp at the block centre.
  CHECK(b.at(1, 1) == Approx(1.0 * 2.5 + 10.0 * 2.5));
  CHECK_THROWS(blockAverage(r, 3));
  std::vector<uint8_t> mask(32, 1);
  mask[size_t(1) * 8 + 5] = 0;  // pixel (5, 1): block (2, 0)
  const std::vector<uint8_t> m = blockAll(mask, 8, 4, 2);
  CHECK(int(m[2]) == 0);
  CHECK(int(m[1]) == 1);
  CHECK(int(m[6]) == 1);
}

TEST_CASE("motion: central gradients of a ramp are its slopes; smoothing keeps a ramp") {
  const Image r = ramp(24, 24, 0.5, -2.0, 3.0);
  const Gradients g = centralGradients(gaussianSmooth(r, 1.5));
  // Beyond the kernel's reach (5 px) from the border, where the repeated edge bends the ramp.
  for (int y = 7; y < 17; ++y)
    for (int x = 7; x < 17; ++x) {
      CHECK(g.dx[size_t(y) * 24 + x] == Approx(0.5).margin(1e-4));
      CHECK(g.dy[size_t(y) * 24 + x] == Approx(-2.0).margin(1e-4));
    }
  CHECK(g.dx[0] == 0.0);
  // Smoothing preserves the sum of a blob well inside the image.
  const Image b = blob(40, 40, 20, 20, 3.0), s = gaussianSmooth(b, 2.0);
  double sb = 0, ss = 0;
  for (size_t i = 0; i < b.pixels.size(); ++i) sb += b.pixels[i], ss += s.pixels[i];
  CHECK(ss == Approx(sb).epsilon(1e-5));
}

TEST_CASE("motion: gradient correlation is 1 under affine intensity changes and falls with a shift") {
  const Image a = blob(64, 64, 30.0, 33.0, 5.0);
  Image scaled = a;
  for (float& v : scaled.pixels) v = 3.0f * v - 7.0f;
  const Gradients ga = centralGradients(a);
  CHECK(gradientCorrelation(ga, centralGradients(scaled)) == Approx(1.0).margin(1e-6));
  Image inverted = a;
  for (float& v : inverted.pixels) v = -v;
  CHECK(gradientCorrelation(ga, centralGradients(inverted)) == Approx(-1.0).margin(1e-6));
  double previous = 1.0;
  for (double shift : {0.5, 1.0, 2.0, 4.0}) {
    const double gc = gradientCorrelation(ga, centralGradients(blob(64, 64, 30.0 + shift, 33.0, 5.0)));
    CHECK(gc < previous);
    previous = gc;
  }
  // A constant image carries no gradient: 0, not NaN.
  CHECK(gradientCorrelation(ga, centralGradients(Image(64, 64))) == 0.0);
  std::vector<uint8_t> none(64 * 64, 0);
  CHECK(gradientCorrelation(ga, ga, none) == 0.0);
}

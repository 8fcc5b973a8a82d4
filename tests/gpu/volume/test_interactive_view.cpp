// Zoom rendering and the high-quality region of the interactive endoscopic view
// (angioscopy/interactive_view.h) on the GPU: the enlargement kernel against its CPU reference in
// double; the enlarged frame within tolerance of the full frame; the high-quality region equal
// to a full fine render inside its rectangle and leaving the rest of the frame untouched.
#include <catch2/catch.hpp>

#include <cmath>

#include "angioscopy/interactive_view.h"
#include "gpu/gpu_fixture.h"
#include "gpu/volume/volume_test_data.h"
#include "render/reference/reference_upscale.h"

using namespace af;

namespace {

const Volume& vessels() {
  static const Volume v = test::makeVesselVolume(48);
  return v;
}

struct Difference {
  double max = 0.0, mean = 0.0;
};

Difference difference(const Image& a, const Image& b, int x0 = 0, int y0 = 0, int w = -1, int h = -1, int ax = 0,
                      int ay = 0) {
  if (w < 0) w = a.width;
  if (h < 0) h = a.height;
  Difference d;
  double sum = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) {
        const double e = std::abs(double(a.at(ax + x, ay + y, c)) - double(b.at(x0 + x, y0 + y, c)));
        d.max = std::max(d.max, e);
        sum += e;
      }
  d.mean = sum / (4.0 * w * h);
  return d;
}

}  // namespace

TEST_CASE("zoom rendering enlarges like its double reference and stays near the full frame", "[volume][zoom]") {
  auto renderer = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(renderer->setVolume(vessels()).ok());
  auto camera = test::angioscopyCamera(vessels(), 96, 96);
  const render::VolumeRenderSettings s = test::angioscopySettings();
  auto view = angioscopy::InteractiveView::create(test::gpu(), *renderer, 96, 96).value();
  const Image full = view->renderAtScale(*camera, s, 1.0, true).value().rgba;
  for (const double scale : {0.5, 0.37}) {
    const angioscopy::ViewFrame zoomed = view->renderAtScale(*camera, s, scale, true).value();
    REQUIRE(zoomed.renderWidth == int(std::lround(96 * scale)));
    // The reduced frame itself, read back from a render of the same size.
    const Image reduced = renderer->renderImage(*camera, s, zoomed.renderWidth, zoomed.renderHeight).value().rgba;
    const Image expected = render::reference::upscaleBicubic(reduced, 96, 96);
    const Difference kernel = difference(zoomed.rgba, expected);
    const Difference vsFull = difference(zoomed.rgba, full);
    INFO("scale " << scale << ": kernel vs reference max " << kernel.max << "; enlarged vs full max " << vsFull.max
                  << " mean " << vsFull.mean);
    CHECK(kernel.max < 1e-5);
    // Zoom rendering's price: the detail the reduced grid cannot hold (measured 0.01-0.02 mean).
    CHECK(vsFull.mean < 0.04);
  }
  // The controller changes the reduced size from frame to frame: the replaced targets are
  // released, not kept for the life of the view (at most the last one's image and readback).
  for (int f = 0; f < 12; ++f) REQUIRE(view->renderAtScale(*camera, s, f % 2 ? 0.5 : 0.4, false).ok());
  CHECK(view->retiredTargets() <= 2);
}

TEST_CASE("the high-quality region is the fine render inside its rectangle and nothing outside", "[volume][zoom]") {
  auto renderer = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(renderer->setVolume(vessels()).ok());
  auto camera = test::angioscopyCamera(vessels(), 80, 64);
  render::VolumeRenderSettings coarse = test::angioscopySettings();
  coarse.stepMm = 0.8;
  render::VolumeRenderSettings fine = test::angioscopySettings();
  fine.stepMm = 0.05;
  fine.earlyTerminationTransmittance = 0.0;
  auto view = angioscopy::InteractiveView::create(test::gpu(), *renderer, 80, 64).value();
  const Image before = view->renderFrame(*camera, coarse, false, true).value().rgba;
  const angioscopy::ScreenRect rect{20, 12, 33, 27};
  const Image after = view->renderHighQualityRegion(*camera, fine, rect, true).value().rgba;
  const Image fineFull = renderer->renderImage(*camera, fine, 80, 64).value().rgba;
  const Difference inside = difference(after, fineFull, rect.x, rect.y, rect.width, rect.height, rect.x, rect.y);
  INFO("inside max " << inside.max);
  CHECK(inside.max < 1e-4);  // the same rays, up to the float rounding of the resampled grid
  CHECK(difference(before, fineFull, rect.x, rect.y, rect.width, rect.height, rect.x, rect.y).max > 1e-3);  // it mattered
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 80; ++x) {
      if (x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height) continue;
      for (int c = 0; c < 4; ++c) REQUIRE(after.at(x, y, c) == before.at(x, y, c));
    }
  CHECK_FALSE(view->renderHighQualityRegion(*camera, fine, {70, 10, 20, 10}, false).ok());
}

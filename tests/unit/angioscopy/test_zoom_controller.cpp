// Zoom rendering's controller: with a frame time proportional to the pixel count it settles at
// the scale that meets the target, stays within its bounds, and ignores nonsense timings.
#include <catch2/catch.hpp>

#include <cmath>

#include "angioscopy/interactive_view.h"

using namespace af::angioscopy;

TEST_CASE("the zoom controller holds the target frame time", "[angioscopy][zoom]") {
  ZoomPolicy policy;
  policy.targetFrameMs = 33.0;
  ZoomController zoom(policy);
  const double fullMs = 120.0;  // a full-resolution frame
  for (int i = 0; i < 40; ++i) zoom.update(fullMs * zoom.scale() * zoom.scale());
  CHECK(fullMs * zoom.scale() * zoom.scale() == Approx(0.9 * 33.0).epsilon(0.01));  // 10 % under the target
  // A frame far too slow for the smallest scale: it stays at the smallest.
  for (int i = 0; i < 40; ++i) zoom.update(1e4);
  CHECK(zoom.scale() == policy.minScale);
  // Fast frames: back to full resolution, never above.
  for (int i = 0; i < 40; ++i) zoom.update(1.0);
  CHECK(zoom.scale() == 1.0);
  zoom.update(std::nan(""));
  zoom.update(-1.0);
  CHECK(zoom.scale() == 1.0);
  ZoomPolicy bad;
  bad.minScale = 0.0;
  CHECK_FALSE(validateZoomPolicy(bad).ok());
}

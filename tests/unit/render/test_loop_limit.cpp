// The arithmetic behind the ray marchers' loop-limit refusals (render/loop_limit.h); the
// refusals themselves are GPU tests (test_drr.cpp, test_projection.cpp, test_raycaster_consistency.cpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "render/loop_limit.h"

using namespace af;

TEST_CASE("the longest chord of a grid is its longest diagonal, also when the axes are sheared", "[render][limit]") {
  const Dims3 d{10, 20, 30};
  Mat3 w(1.0);
  w[0][0] = 1.0, w[1][1] = 2.0, w[2][2] = 3.0;
  CHECK(render::gridDiagonalMm(d, w) == Approx(std::sqrt(10.0 * 10.0 + 40.0 * 40.0 + 90.0 * 90.0)));
  // x sheared along y: the diagonals (10, +-20 + 10, +-30) differ; the longest has |y| = 30.
  Mat3 shear(1.0);
  shear[0][1] = 1.0;
  CHECK(render::gridDiagonalMm(d, shear) == Approx(std::sqrt(10.0 * 10.0 + 30.0 * 30.0 + 30.0 * 30.0)));
}

TEST_CASE("at the smallest step named, a ray takes no more samples than allowed", "[render][limit]") {
  CHECK(render::raySamples(10.0, 1.0) == 11.0);  // samples at 0, 1, ..., 10 mm
  CHECK(render::raySamples(10.5, 1.0) == 11.0);
  for (double chord : {33.0, 296.85, 1385.6})
    for (double maxSamples : {65534.0, 32767.5}) {
      const double step = render::smallestStepMm(chord, maxSamples);
      INFO("chord " << chord << " mm, at most " << maxSamples << " samples: step " << step << " mm");
      CHECK(render::raySamples(chord, step) <= maxSamples);
      CHECK(render::raySamples(chord, step - 2e-4) > 0.98 * maxSamples);  // and not much larger than needed
    }
}

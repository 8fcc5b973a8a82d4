// The adaptive sample lattice of render/volume/ray_lattice.h against its closed forms.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/volume/ray_lattice.h"

using af::render::AdaptiveSampling;
using af::render::RayLattice;

TEST_CASE("the uniform lattice is t_k = k h", "[lattice]") {
  const RayLattice l(0.25);
  CHECK_FALSE(l.adaptive());
  for (int k = -4; k < 40; ++k) {
    CHECK(l.position(k) == Approx(0.25 * k).margin(1e-15));
    CHECK(l.thickness(k) == 0.25);
  }
  int64_t a = 0, b = 0;
  l.range(0.3, 1.0, a, b);
  CHECK(a == 2);
  CHECK(b == 4);
}

TEST_CASE("the adaptive lattice spaces samples in proportion to the distance", "[lattice]") {
  AdaptiveSampling s;
  s.enabled = true;
  s.fullResolutionMm = 5.0;
  s.maxStepMm = 1.6;
  const double h = 0.2;
  const RayLattice l(h, s);
  // u(t) inverts t_k, is continuous and has derivative 1 / h(t) in each of its three pieces.
  for (int k = 0; k < 200; ++k) CHECK(l.index(l.position(k)) == Approx(double(k)).margin(1e-9));
  const double b = 5.0 * 1.6 / h;  // where the spacing reaches its cap: 40 mm
  for (double t : {1.0, 4.9, 5.0, 5.1, 12.0, 39.9, 40.0, 40.1, 80.0}) {
    const double e = 1e-6;
    CHECK((l.index(t + e) - l.index(t - e)) / (2 * e) == Approx(1.0 / l.spacingAt(t)).epsilon(1e-4));
  }
  CHECK(l.spacingAt(2.0) == h);
  CHECK(l.spacingAt(10.0) == Approx(h * 10.0 / 5.0));
  CHECK(l.spacingAt(100.0) == 1.6);
  CHECK(l.index(b) == Approx(25.0 + 25.0 * std::log(8.0)));
  // Thickness is the distance to the next sample: h near the eye, about h(t) farther out.
  CHECK(l.thickness(3) == Approx(h));
  const int64_t k = int64_t(std::floor(l.index(20.0)));
  CHECK(l.thickness(k) == Approx(l.position(k + 1) - l.position(k)));
  CHECK(l.thickness(k) == Approx(l.spacingAt(l.position(k))).epsilon(0.05));
  // Fewer samples than the uniform lattice over the same depth.
  int64_t a = 0, z = 0;
  l.range(0.0, 100.0, a, z);
  CHECK(z - a + 1 < 100.0 / h / 4.0);
  // Opacity correction off: every sample stands for h.
  s.opacityCorrection = false;
  CHECK(RayLattice(h, s).thickness(k) == h);
}

TEST_CASE("adaptive sampling ranges are checked", "[lattice]") {
  AdaptiveSampling s;
  s.enabled = true;
  CHECK(af::render::validateAdaptiveSampling(s, 0.5).ok());
  s.maxStepMm = 0.1;
  CHECK_FALSE(af::render::validateAdaptiveSampling(s, 0.5).ok());
  s.maxStepMm = 2.0;
  s.fullResolutionMm = std::nan("");
  CHECK_FALSE(af::render::validateAdaptiveSampling(s, 0.5).ok());
}

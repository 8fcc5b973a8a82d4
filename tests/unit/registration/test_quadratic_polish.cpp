// The quadratic polish (engine/registration/quadratic_polish.h) against closed forms: one step
// reaches the minimum of an exact quadratic; on a quadratic with small-scale bumps (the sampled
// metric's roughness) it reaches the smooth minimum where a local search stops on a bump; it
// refuses saddles, steps outside its stencil and stencils that lose the overlap.
#include <catch2/catch.hpp>

#include <cmath>

#include "registration/quadratic_polish.h"

using namespace af;
using namespace af::registration;

namespace {
constexpr int kN = 6;

// A fixed symmetric positive definite matrix with coupling between all parameters (like
// rotation and translation in a rigid registration).
double hessianEntry(int i, int j) { return i == j ? 2.0 + 0.5 * i : 0.3 / (1.0 + std::abs(i - j)); }

double quadratic(const std::vector<double>& x, const std::vector<double>& minimum) {
  double f = 0.0;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j)
      f += 0.5 * (x[size_t(i)] - minimum[size_t(i)]) * hessianEntry(i, j) * (x[size_t(j)] - minimum[size_t(j)]);
  return f - 3.0;
}

double maxDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
}  // namespace

TEST_CASE("One polish step reaches the minimum of a coupled quadratic", "[registration]") {
  const std::vector<double> minimum = {0.011, -0.02, 0.005, 0.017, -0.009, 0.013};
  CostFunction cost = [&](const std::vector<double>& x) -> Result<double> { return quadratic(x, minimum); };
  auto r = polishQuadratic(cost, std::vector<double>(kN, 0.0), 0.05, 1.0);
  REQUIRE(r.ok());
  CHECK(r->applied);
  CHECK(r->reason == "applied");
  CHECK(r->evaluations == 1 + 2 * kN + 2 * kN * (kN - 1));  // 73
  CHECK(maxDistance(r->x, minimum) < 1e-9);
}

TEST_CASE("The polish sees through small-scale bumps to the smooth minimum", "[registration]") {
  // Bumps of amplitude 2e-6 and period 1e-3 on a quadratic with curvature ~2: every point within
  // ~1e-3 of the minimum is as good as the minimum to a local search.
  const std::vector<double> minimum = {0.0021, -0.0013, 0.0008, 0.0017, -0.0024, 0.0009};
  CostFunction cost = [&](const std::vector<double>& x) -> Result<double> {
    double bumps = 0.0;
    for (int i = 0; i < kN; ++i) bumps += 2e-6 * std::sin(2.0 * M_PI * x[size_t(i)] / 1e-3 + i);
    return quadratic(x, minimum) + bumps;
  };
  std::vector<double> x(kN, 0.0);
  for (int round = 0; round < 2; ++round) {
    auto r = polishQuadratic(cost, x, 0.05, 1.0);
    REQUIRE(r.ok());
    REQUIRE(r->applied);
    x = r->x;
  }
  // Gradient noise ~ amplitude / h = 4e-5 against curvature ~2: error ~ 2e-5.
  CHECK(maxDistance(x, minimum) < 1e-4);
}

TEST_CASE("The polish refuses saddles, long steps and lost overlap", "[registration]") {
  const std::vector<double> x0(kN, 0.0);
  SECTION("saddle") {
    CostFunction cost = [](const std::vector<double>& x) -> Result<double> {
      double f = 0.0;
      for (int i = 0; i < kN; ++i) f += (i == 2 ? -1.0 : 1.0) * (x[size_t(i)] - 0.01) * (x[size_t(i)] - 0.01);
      return f;
    };
    auto r = polishQuadratic(cost, x0, 0.05, 1.0);
    REQUIRE(r.ok());
    CHECK_FALSE(r->applied);
    CHECK(r->reason == "not a minimum");
    CHECK(r->x == x0);
  }
  SECTION("the minimum lies outside the stencil") {
    const std::vector<double> minimum = {0.3, 0.0, 0.0, 0.0, 0.0, 0.0};
    CostFunction cost = [&](const std::vector<double>& x) -> Result<double> { return quadratic(x, minimum); };
    auto r = polishQuadratic(cost, x0, 0.05, 1.0);
    REQUIRE(r.ok());
    CHECK_FALSE(r->applied);
    CHECK(r->reason == "step leaves the stencil");
    CHECK(r->stepLength > 0.05);
    CHECK(r->x == x0);
  }
  SECTION("a stencil point without overlap") {
    const std::vector<double> minimum(kN, 0.001);
    CostFunction cost = [&](const std::vector<double>& x) -> Result<double> {
      return x[4] > 0.04 ? 1.0 : quadratic(x, minimum);  // 1.0: the registration's no-overlap cost
    };
    auto r = polishQuadratic(cost, x0, 0.05, 1.0);
    REQUIRE(r.ok());
    CHECK_FALSE(r->applied);
    CHECK(r->reason == "cost failed");
  }
  SECTION("errors of the cost function are returned") {
    int calls = 0;
    CostFunction cost = [&](const std::vector<double>&) -> Result<double> {
      if (++calls == 10) return makeError(ErrorCode::Cancelled, "cancelled");
      return 0.0;
    };
    auto r = polishQuadratic(cost, x0, 0.05, 1.0);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::Cancelled);
  }
}

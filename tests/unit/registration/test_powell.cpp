// Powell + Brent on functions with known minima, the honest convergence flag, and error passing.
#include <catch2/catch.hpp>

#include <cmath>

#include "registration/powell.h"

using namespace af;
using namespace af::registration;

namespace {
// A rotated, anisotropic 6-D bowl with its minimum at (1, -2, 3, 0.5, -4, 2).
Result<double> bowl(const std::vector<double>& x) {
  const double target[6] = {1, -2, 3, 0.5, -4, 2};
  double d[6];
  for (int i = 0; i < 6; ++i) d[i] = x[size_t(i)] - target[i];
  const double a = d[0] + 0.5 * d[1], b = d[1] - 0.3 * d[2], c = d[2] + 0.2 * d[0];
  return 3 * a * a + b * b + 0.5 * c * c + 2 * d[3] * d[3] + (d[4] + d[5]) * (d[4] + d[5]) + 0.3 * d[5] * d[5];
}
}  // namespace

TEST_CASE("Powell finds the minimum of a coupled quadratic and says it converged", "[registration]") {
  PowellOptions o;
  o.lineTolerance = 1e-4;
  o.parameterTolerance = 1e-3;
  o.relativeTolerance = 1e-10;
  o.maxIterations = 50;
  auto r = minimizePowell(bowl, std::vector<double>(6, 0.0), o);
  REQUIRE(r.ok());
  CHECK(r->converged);
  CHECK(r->stopReason == "converged");
  const double target[6] = {1, -2, 3, 0.5, -4, 2};
  for (int i = 0; i < 6; ++i) CHECK(r->x[size_t(i)] == Approx(target[i]).margin(0.01));
  CHECK(r->cost == Approx(0.0).margin(1e-5));
}

TEST_CASE("Powell reports a run that hit its evaluation budget as not converged", "[registration]") {
  PowellOptions o;
  o.maxEvaluations = 15;
  auto r = minimizePowell(bowl, std::vector<double>(6, 0.0), o);
  REQUIRE(r.ok());
  CHECK_FALSE(r->converged);
  CHECK(r->stopReason == "max_evaluations");
  CHECK(r->evaluations == 15);
  CHECK(r->cost <= *bowl(std::vector<double>(6, 0.0)));
}

TEST_CASE("Powell passes errors of the cost function through", "[registration]") {
  int calls = 0;
  CostFunction failing = [&](const std::vector<double>& x) -> Result<double> {
    if (++calls > 5) return makeError(ErrorCode::Cancelled, "stop");
    return bowl(x);
  };
  auto r = minimizePowell(failing, std::vector<double>(6, 0.0), PowellOptions{});
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::Cancelled);
}

TEST_CASE("Brent's bracketing walks far enough for a distant minimum", "[registration]") {
  CostFunction far = [](const std::vector<double>& x) -> Result<double> {
    return std::pow(x[0] - 40.0, 2) + std::pow(x[1] + 25.0, 2);
  };
  PowellOptions o;
  o.initialStep = 1.0;
  o.lineTolerance = 1e-3;
  auto r = minimizePowell(far, {0.0, 0.0}, o);
  REQUIRE(r.ok());
  CHECK(r->x[0] == Approx(40.0).margin(0.01));
  CHECK(r->x[1] == Approx(-25.0).margin(0.01));
}

#include "registration/quadratic_polish.h"

#include <algorithm>
#include <cmath>

namespace af::registration {

namespace {
// Cholesky of a symmetric n x n matrix (row major) in place; false when not positive definite.
bool cholesky(std::vector<double>& a, int n) {
  for (int j = 0; j < n; ++j) {
    double d = a[size_t(j * n + j)];
    for (int k = 0; k < j; ++k) d -= a[size_t(j * n + k)] * a[size_t(j * n + k)];
    if (!(d > 0.0)) return false;
    const double l = std::sqrt(d);
    a[size_t(j * n + j)] = l;
    for (int i = j + 1; i < n; ++i) {
      double s = a[size_t(i * n + j)];
      for (int k = 0; k < j; ++k) s -= a[size_t(i * n + k)] * a[size_t(j * n + k)];
      a[size_t(i * n + j)] = s / l;
    }
  }
  return true;
}

// Solves L L^T x = b with the factor from cholesky().
std::vector<double> solveCholesky(const std::vector<double>& l, int n, std::vector<double> b) {
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < i; ++k) b[size_t(i)] -= l[size_t(i * n + k)] * b[size_t(k)];
    b[size_t(i)] /= l[size_t(i * n + i)];
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k < n; ++k) b[size_t(i)] -= l[size_t(k * n + i)] * b[size_t(k)];
    b[size_t(i)] /= l[size_t(i * n + i)];
  }
  return b;
}
}  // namespace

Result<QuadraticPolishResult> polishQuadratic(const CostFunction& cost, const std::vector<double>& x0, double h,
                                              double rejectAbove) {
  const int n = int(x0.size());
  QuadraticPolishResult r;
  r.x = x0;
  bool finite = true;
  auto at = [&](int i, double si, int j, double sj) -> Result<double> {
    std::vector<double> x = x0;
    if (i >= 0) x[size_t(i)] += si * h;
    if (j >= 0) x[size_t(j)] += sj * h;
    AF_ASSIGN(const double c, cost(x));
    ++r.evaluations;
    if (!std::isfinite(c) || c >= rejectAbove) finite = false;
    return c;
  };
  AF_ASSIGN(const double f0, at(-1, 0, -1, 0));
  const size_t un = size_t(n);
  std::vector<double> plus(un), minus(un), g(un), hess(un * un);
  for (int i = 0; i < n; ++i) {
    AF_ASSIGN(plus[size_t(i)], at(i, 1, -1, 0));
    AF_ASSIGN(minus[size_t(i)], at(i, -1, -1, 0));
    g[size_t(i)] = (plus[size_t(i)] - minus[size_t(i)]) / (2.0 * h);
    hess[size_t(i * n + i)] = (plus[size_t(i)] - 2.0 * f0 + minus[size_t(i)]) / (h * h);
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      AF_ASSIGN(const double pp, at(i, 1, j, 1));
      AF_ASSIGN(const double pm, at(i, 1, j, -1));
      AF_ASSIGN(const double mp, at(i, -1, j, 1));
      AF_ASSIGN(const double mm, at(i, -1, j, -1));
      const double hij = (pp - pm - mp + mm) / (4.0 * h * h);
      hess[size_t(i * n + j)] = hij;
      hess[size_t(j * n + i)] = hij;
    }
  if (!finite) {
    r.reason = "cost failed";
    return r;
  }
  std::vector<double> factor = hess;
  if (!cholesky(factor, n)) {
    r.reason = "not a minimum";
    return r;
  }
  std::vector<double> step = solveCholesky(factor, n, g);
  double inf = 0.0, two = 0.0;
  for (double& s : step) {
    s = -s;
    inf = std::max(inf, std::abs(s));
    two += s * s;
  }
  r.stepLength = std::sqrt(two);
  if (!(inf <= h)) {
    r.reason = "step leaves the stencil";
    return r;
  }
  for (int i = 0; i < n; ++i) r.x[size_t(i)] += step[size_t(i)];
  r.applied = true;
  r.reason = "applied";
  return r;
}

}  // namespace af::registration

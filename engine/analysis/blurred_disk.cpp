#include "analysis/blurred_disk.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace af::analysis {

namespace {

// exp(-x) I0(x) (Abramowitz and Stegun 9.8.1-2, |error| < 2e-7 relative).
double besselI0Scaled(double x) {
  x = std::abs(x);
  if (x < 3.75) {
    const double t = (x / 3.75) * (x / 3.75);
    const double i0 = 1.0 + t * (3.5156229 + t * (3.0899424 + t * (1.2067492 + t * (0.2659732 + t * (0.0360768 + t * 0.0045813)))));
    return i0 * std::exp(-x);
  }
  const double t = 3.75 / x;
  return (0.39894228 + t * (0.01328592 + t * (0.00225319 + t * (-0.00157565 + t * (0.00916281 + t * (-0.02057706 +
         t * (0.02635537 + t * (-0.01647633 + t * 0.00392377)))))))) / std::sqrt(x);
}

struct Table {
  std::vector<double> q, r25, r50, r75;
};

double levelRadiusDirect(double q, double level) {
  if (blurredDiskProfile(0.0, q) <= level) return -1.0;
  double a = 0.0, b = q + 8.0;
  for (int it = 0; it < 44; ++it) {
    const double m = 0.5 * (a + b);
    (blurredDiskProfile(m, q) > level ? a : b) = m;
  }
  return 0.5 * (a + b);
}

const Table& table() {
  static const Table t = [] {
    Table tb;
    for (double q = 0.3; q <= 60.0; q *= 1.04) {
      tb.q.push_back(q);
      tb.r25.push_back(levelRadiusDirect(q, 0.25));
      tb.r50.push_back(levelRadiusDirect(q, 0.50));
      tb.r75.push_back(levelRadiusDirect(q, 0.75));
    }
    return tb;
  }();
  return t;
}

// Inverse of a monotonic tabulated function y(q) over the entries where it is defined.
double invert(const std::vector<double>& q, const std::vector<double>& y, double value, bool increasing) {
  for (size_t i = 1; i < q.size(); ++i) {
    const double a = y[i - 1], b = y[i];
    if (a < 0.0 || b < 0.0) continue;
    const bool inside = increasing ? (value >= a && value <= b) : (value <= a && value >= b);
    if (inside) {
      const double w = b != a ? (value - a) / (b - a) : 0.0;
      return q[i - 1] + w * (q[i] - q[i - 1]);
    }
  }
  return -1.0;
}

}  // namespace

double blurredDiskProfile(double r, double q) {
  if (q <= 0.0) return 0.0;
  r = std::abs(r);
  if (r == 0.0) return 1.0 - std::exp(-0.5 * q * q);
  // The integrand is a Gaussian bump of width 1 around rho = r: integrate over [0, q] with
  // Simpson steps fine enough for it, only where it is not negligible.
  const double a = std::max(0.0, r - 9.0), b = std::min(q, r + 9.0);
  if (b <= a) return 0.0;
  const int n = 2 * std::max(16, int(std::ceil((b - a) * 6.0)));
  const double h = (b - a) / n;
  auto f = [&](double rho) { return rho * std::exp(-0.5 * (r - rho) * (r - rho)) * besselI0Scaled(r * rho); };
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return std::clamp(sum * h / 3.0, 0.0, 1.0);
}

double blurredDiskLevelRadius(double q, double level) { return levelRadiusDirect(q, level); }

double diskRadiusFromLevelRadius(double r, double level) {
  const Table& t = table();
  const std::vector<double>& y = level == 0.25 ? t.r25 : level == 0.75 ? t.r75 : t.r50;
  if (level != 0.25 && level != 0.5 && level != 0.75) return -1.0;
  if (r > y.back()) return t.q.back() + (r - y.back());  // beyond the table: the edge is straight
  return invert(t.q, y, r, true);
}

double tabulatedLevelRadius(double q, double level) {
  const Table& t = table();
  if (level != 0.25 && level != 0.5 && level != 0.75) return -1.0;
  const std::vector<double>& y = level == 0.25 ? t.r25 : level == 0.75 ? t.r75 : t.r50;
  if (q >= t.q.back()) return y.back() + (q - t.q.back());
  if (q <= t.q.front()) return y.front();
  const size_t i = size_t(std::upper_bound(t.q.begin(), t.q.end(), q) - t.q.begin());
  if (y[i - 1] < 0.0 || y[i] < 0.0) return y[i] < 0.0 ? -1.0 : y[i];
  const double w = (q - t.q[i - 1]) / (t.q[i] - t.q[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

double diskRadiusFromEdgeRatio(double ratio) {
  const Table& t = table();
  std::vector<double> g(t.q.size(), -1.0);
  for (size_t i = 0; i < t.q.size(); ++i)
    if (t.r75[i] > 0.0) g[i] = (t.r25[i] - t.r75[i]) / t.r50[i];
  return invert(t.q, g, ratio, false);
}

}  // namespace af::analysis

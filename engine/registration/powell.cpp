#include "registration/powell.h"

#include <algorithm>
#include <cmath>

namespace af::registration {

namespace {

constexpr double kGolden = 1.618033988749895;
constexpr double kGoldenSection = 0.3819660112501051;  // 2 - golden ratio

struct EvaluationBudgetExceeded {};

class Minimizer {
 public:
  Minimizer(const CostFunction& cost, const PowellOptions& o) : cost_(cost), o_(o) {}
  int evaluations = 0;
  Error error;
  bool failed = false;

  // Cost at x + t * d. Errors and budget overrun unwind through the exception (the line
  // search code stays readable); minimize() turns them back into results.
  double along(const std::vector<double>& x, const std::vector<double>& d, double t) {
    std::vector<double> p(x.size());
    for (size_t i = 0; i < x.size(); ++i) p[i] = x[i] + t * d[i];
    return at(p);
  }
  double at(const std::vector<double>& p) {
    if (evaluations >= o_.maxEvaluations) throw EvaluationBudgetExceeded{};
    ++evaluations;
    Result<double> r = cost_(p);
    if (!r.ok()) {
      error = r.error();
      failed = true;
      throw EvaluationBudgetExceeded{};
    }
    return *r;
  }

  // Minimises along unit direction d from x (cost fx there); moves x, returns the new cost.
  double lineMinimize(std::vector<double>& x, const std::vector<double>& d, double fx) {
    // Bracket: (a, b, c) with f(b) <= f(a), f(c).
    double a = -o_.initialStep, b = 0.0, c = o_.initialStep;
    double fa = along(x, d, a), fb = fx, fc = along(x, d, c);
    if (fa < fb || fc < fb) {
      // Walk downhill with golden-ratio expansion until the cost rises again.
      double sign = fc < fa ? 1.0 : -1.0;
      double prev = 0.0, fprev = fx, cur = sign * o_.initialStep, fcur = sign > 0 ? fc : fa;
      double next = cur + kGolden * (cur - prev), fnext;
      for (;;) {
        if (std::abs(next) > o_.maxStep) next = sign * o_.maxStep;
        fnext = along(x, d, next);
        if (fnext >= fcur || std::abs(next) >= o_.maxStep) break;
        prev = cur; fprev = fcur;
        cur = next; fcur = fnext;
        next = cur + kGolden * (cur - prev);
      }
      if (fnext < fcur) {  // hit maxStep still descending: take the far point
        return move(x, d, next, fnext);
      }
      a = prev; fa = fprev; b = cur; fb = fcur; c = next; fc = fnext;
      if (a > c) { std::swap(a, c); std::swap(fa, fc); }
    }
    // Brent's method on [a, c] around b.
    double lo = a, hi = c, xb = b, w = b, v = b, fxb = fb, fw = fb, fv = fb, dStep = 0.0, e = 0.0;
    for (int iter = 0; iter < 100; ++iter) {
      const double xm = 0.5 * (lo + hi), tol1 = 0.5 * o_.lineTolerance, tol2 = 2.0 * tol1;
      if (std::abs(xb - xm) <= tol2 - 0.5 * (hi - lo)) break;
      bool golden = true;
      if (std::abs(e) > tol1) {
        double r = (xb - w) * (fxb - fv), q = (xb - v) * (fxb - fw), p = (xb - v) * q - (xb - w) * r;
        q = 2.0 * (q - r);
        if (q > 0.0) p = -p;
        q = std::abs(q);
        const double eOld = e;
        e = dStep;
        if (!(std::abs(p) >= std::abs(0.5 * q * eOld) || p <= q * (lo - xb) || p >= q * (hi - xb))) {
          dStep = p / q;
          const double u = xb + dStep;
          if (u - lo < tol2 || hi - u < tol2) dStep = xm >= xb ? tol1 : -tol1;
          golden = false;
        }
      }
      if (golden) {
        e = xb >= xm ? lo - xb : hi - xb;
        dStep = kGoldenSection * e;
      }
      const double u = std::abs(dStep) >= tol1 ? xb + dStep : xb + (dStep >= 0 ? tol1 : -tol1);
      const double fu = along(x, d, u);
      if (fu <= fxb) {
        (u >= xb ? lo : hi) = xb;
        v = w; fv = fw; w = xb; fw = fxb; xb = u; fxb = fu;
      } else {
        (u < xb ? lo : hi) = u;
        if (fu <= fw || w == xb) { v = w; fv = fw; w = u; fw = fu; }
        else if (fu <= fv || v == xb || v == w) { v = u; fv = fu; }
      }
    }
    return move(x, d, xb, fxb);
  }

 private:
  static double move(std::vector<double>& x, const std::vector<double>& d, double t, double f) {
    for (size_t i = 0; i < x.size(); ++i) x[i] += t * d[i];
    return f;
  }
  const CostFunction& cost_;
  const PowellOptions& o_;
};

double norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double c : v) s += c * c;
  return std::sqrt(s);
}

}  // namespace

Result<PowellResult> minimizePowell(const CostFunction& cost, std::vector<double> x, const PowellOptions& o) {
  const size_t n = x.size();
  Minimizer m(cost, o);
  PowellResult result;
  std::vector<std::vector<double>> dirs(n);
  for (size_t i = 0; i < n; ++i) {
    dirs[i].assign(n, 0.0);
    dirs[i][i] = 1.0;
  }
  double fret = 0.0;
  try {
    fret = m.at(x);
    result.stopReason = "max_iterations";
    for (int iter = 1; iter <= o.maxIterations; ++iter) {
      result.iterations = iter;
      const std::vector<double> start = x;
      const double fStart = fret;
      size_t biggest = 0;
      double biggestDrop = 0.0;
      for (size_t i = 0; i < n; ++i) {
        const double before = fret;
        fret = m.lineMinimize(x, dirs[i], fret);
        if (before - fret > biggestDrop) { biggestDrop = before - fret; biggest = i; }
      }
      std::vector<double> moved(n);
      double maxMove = 0.0;
      for (size_t i = 0; i < n; ++i) {
        moved[i] = x[i] - start[i];
        maxMove = std::max(maxMove, std::abs(moved[i]));
      }
      const bool smallDrop = 2.0 * (fStart - fret) <= o.relativeTolerance * (std::abs(fStart) + std::abs(fret)) + 1e-15;
      if (smallDrop && maxMove <= o.parameterTolerance) {
        result.converged = true;
        result.stopReason = "converged";
        break;
      }
      // Replace the direction of largest decrease by the sweep's net direction when that is
      // still promising (Powell's test), keeping the set from becoming linearly dependent.
      const double len = norm(moved);
      if (len <= 0.0) continue;
      std::vector<double> extrapolated(n);
      for (size_t i = 0; i < n; ++i) extrapolated[i] = 2.0 * x[i] - start[i];
      const double fExt = m.at(extrapolated);
      if (fExt < fStart) {
        const double t = 2.0 * (fStart - 2.0 * fret + fExt) * std::pow(fStart - fret - biggestDrop, 2) -
                         biggestDrop * std::pow(fStart - fExt, 2);
        if (t < 0.0) {
          for (double& c : moved) c /= len;
          fret = m.lineMinimize(x, moved, fret);
          dirs[biggest] = dirs[n - 1];
          dirs[n - 1] = moved;
        }
      }
    }
  } catch (const EvaluationBudgetExceeded&) {
    if (m.failed) return m.error;
    result.stopReason = "max_evaluations";
    result.converged = false;
  }
  result.x = x;
  result.cost = fret;
  result.evaluations = m.evaluations;
  return result;
}

}  // namespace af::registration

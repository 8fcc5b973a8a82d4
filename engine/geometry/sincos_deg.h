// Sine and cosine of an angle in degrees, for the per-frame C-arm update.
//
// Why not std::sin(degToRad(a)): (1) the reduction is done in degrees, where it is exact, so
// integer angles (90, 180, -90, 30 ...) return the correctly rounded table value and quarter turns
// give exact 0 and +-1 (std::cos(kPi / 2) is 6e-17, which leaks into the matrices at the poles and
// lateral views); (2) it is inline, branch-free and short: a 1-degree table plus a degree-7
// polynomial on |r| <= 0.5 deg, about 3x faster than glibc's sincos, which matters for the 0.1 us
// budget of a full matrix update (three angles per update).
#pragma once

#include <cmath>

namespace af::geometry {

struct SinCos {
  double sin;
  double cos;
};

namespace detail {
struct SinCosTable {
  SinCos value[360];  // sin and cos of k degrees, correctly rounded (via long double)
  SinCosTable() {
    const long double degToRad = 3.14159265358979323846264338327950288L / 180.0L;
    for (int k = 0; k < 360; ++k) {
      value[k] = {static_cast<double>(std::sin(k * degToRad)), static_cast<double>(std::cos(k * degToRad))};
    }
    for (int q = 0; q < 4; ++q) {  // exact quarter turns
      value[90 * q].sin = q == 1 ? 1.0 : q == 3 ? -1.0 : 0.0;
      value[90 * q].cos = q == 0 ? 1.0 : q == 2 ? -1.0 : 0.0;
    }
  }
};
inline const SinCosTable& sinCosTable() {
  static const SinCosTable table;
  return table;
}
}  // namespace detail

// Within 1 ulp (about 0.5 ulp plus 1e-20) for |angleDeg| < 2^51; NaN or larger in, NaN out.
inline SinCos sinCosDeg(double angleDeg) {
  if (!(std::abs(angleDeg) < 2251799813685248.0)) return {std::nan(""), std::nan("")};
  // Nearest integer degree by the 1.5 * 2^52 rounding trick (no libm call, round-to-nearest
  // mode); the remainder is exact.
  constexpr double kRound = 6755399441055744.0;
  const double kDeg = (angleDeg + kRound) - kRound;
  const double x = (angleDeg - kDeg) * (3.14159265358979323846 / 180.0);  // |x| <= 0.0088 rad
  long long k = static_cast<long long>(kDeg) % 360;
  k += k < 0 ? 360 : 0;
  const SinCos& t = detail::sinCosTable().value[k];
  // sin x = x (1 - x^2/6 + x^4/120 - x^6/5040), 1 - cos x = x^2/2 - x^4/24 + x^6/720; the next
  // terms are below 1e-21 relative. Adding small corrections to the table value keeps its rounding.
  const double z = x * x;
  const double sinX = x + x * z * (-1.0 / 6 + z * (1.0 / 120 - z * (1.0 / 5040)));
  const double oneMinusCosX = z * (0.5 + z * (-1.0 / 24 + z * (1.0 / 720)));
  return {t.sin + (t.cos * sinX - t.sin * oneMinusCosX), t.cos - (t.sin * sinX + t.cos * oneMinusCosX)};
}

}  // namespace af::geometry

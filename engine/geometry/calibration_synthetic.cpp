#include "geometry/calibration_synthetic.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace af::geometry {
namespace {

// Platform-independent uniform in [-1, 1): std::uniform_real_distribution is not specified
// bit-exactly across standard libraries, mt19937_64 is.
double uniformSigned(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

// a0 sin(alpha + p0) + a1 sin(2 alpha + p1) cos(beta) + a2 sin(beta + p2) + a3 cos(alpha + p3) sin(beta)
struct Wobble {
  double amp[4];
  double phase[4];
  double at(double alphaRad, double betaRad) const {
    return amp[0] * std::sin(alphaRad + phase[0]) + amp[1] * std::sin(2 * alphaRad + phase[1]) * std::cos(betaRad) +
           amp[2] * std::sin(betaRad + phase[2]) + amp[3] * std::cos(alphaRad + phase[3]) * std::sin(betaRad);
  }
};

Wobble makeWobble(std::mt19937_64& rng, double scale) {
  Wobble w{};
  for (int k = 0; k < 4; ++k) {
    w.amp[k] = 0.5 * scale * uniformSigned(rng);
    w.phase[k] = kPi * uniformSigned(rng);
  }
  return w;
}

double roundTo(double v, double scale) {
  const double r = std::nearbyint(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0" in files
}

}  // namespace

Result<CalibrationTable> generateSyntheticCalibration(const SyntheticCalibrationSpec& spec) {
  if (spec.decimals < 0 || spec.decimals > 12)
    return makeError(ErrorCode::InvalidArgument, "synthetic calibration: decimals must be 0..12");
  std::mt19937_64 rng(spec.seed);
  Wobble wobble[9];
  for (int k = 0; k < 9; ++k) wobble[k] = makeWobble(rng, k < 3 ? spec.wobbleDeg : spec.wobbleMm);
  const double scale = std::pow(10.0, spec.decimals);

  std::vector<CalibrationDeviation> samples;
  samples.reserve(static_cast<size_t>(std::max(spec.primary.count, 0)) * std::max(spec.secondary.count, 0));
  for (int j = 0; j < spec.secondary.count; ++j) {
    for (int i = 0; i < spec.primary.count; ++i) {
      const double a = degToRad(spec.primary.angleDeg(i)), b = degToRad(spec.secondary.angleDeg(j));
      // Gravity (world -y) in the gantry frame: g_G = R^T (0, -1, 0), R = Rz(a) Rx(b).
      const Vec3 g(-std::sin(a), -std::cos(a) * std::cos(b), std::cos(a) * std::sin(b));
      const Vec3 gPerp(g.x, 0.0, g.z);                     // across the arm (gantry y)
      const Vec3 tiltAxis(gPerp.z, 0.0, -gPerp.x);         // y x g_perp
      Vec3 parts[3] = {spec.tiltDeg * tiltAxis, spec.sourceSagMm * gPerp, spec.detectorSagMm * gPerp};
      for (int k = 0; k < 9; ++k) parts[k / 3][k % 3] += wobble[k].at(a, b);
      CalibrationDeviation d;
      for (int k = 0; k < 3; ++k) {
        d.rotationDeg[k] = roundTo(parts[0][k], scale);
        d.sourceOffsetMm[k] = roundTo(parts[1][k], scale);
        d.detectorOffsetMm[k] = roundTo(parts[2][k], scale);
      }
      samples.push_back(d);
    }
  }
  // A grid spanning -180..180 needs equal end columns; the model is periodic, rounding may not be.
  const AngleGrid& p = spec.primary;
  if (p.count >= 2 && std::abs(p.endDeg() - p.startDeg - 360.0) < 1e-9)
    for (int j = 0; j < spec.secondary.count; ++j)
      samples[static_cast<size_t>(j) * p.count + p.count - 1] = samples[static_cast<size_t>(j) * p.count];
  return CalibrationTable::create(spec.primary, spec.secondary, std::move(samples),
                                  "synthetic (gravity sag + seeded wobble), seed " + std::to_string(spec.seed));
}

SyntheticCalibrationSpec sampleCalibrationSpec() {
  SyntheticCalibrationSpec spec;
  spec.primary = AngleGrid{-180.0, 30.0, 12};
  spec.secondary = AngleGrid{-90.0, 15.0, 13};
  spec.seed = 2009;  // the seed paper's year
  spec.decimals = 4;
  return spec;
}

}  // namespace af::geometry

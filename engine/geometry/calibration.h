// Calibration table: measured deviations of the real C-arm from the ideal geometry, sampled on a
// regular (primary, secondary) angle grid over the hemisphere, as with a dodecahedron phantom in
// practice (seed 000, section 3.2). Between samples the deviations are interpolated bilinearly
// ("linearly averaged from the neighbouring calibrated data"): exact at the samples, continuous
// everywhere, including across primary = +-180 when the grid spans the full circle.
//
// Deviations are expressed in the gantry frame: the axes of Rz(primary) * Rx(secondary) with the
// origin at the isocenter (x = the C-arm's left-right axis, y = the ideal central ray from source
// to detector, z = completing; at 0/0 these are the RAS axes). Measuring in that frame keeps the
// values smooth as the C-arm moves and makes the y component of detectorOffsetMm the SID deviation
// (positive: detector further from the source). How they enter the model: carm_geometry.h.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/input_range.h"
#include "core/math.h"
#include "core/result.h"

namespace af::geometry {

struct CalibrationDeviation {
  Vec3 rotationDeg{0.0};       // rotation vector (axis * angle), degrees, gantry frame
  Vec3 sourceOffsetMm{0.0};    // gantry frame
  Vec3 detectorOffsetMm{0.0};  // gantry frame; .y is the SID deviation
};

// Deviations beyond these are not calibration residuals but a wrong file or a broken machine
// (docs/INPUT_RANGES.md: a calibration file's rotation_deg, source_offset_mm, detector_offset_mm,
// per component; the rotation's angle, |rotation vector|, is at most the same 10 deg).
inline constexpr InputRange kCalibrationRotationDegRange{-10.0, 10.0, "deg",
                                                         "the rotation's angle is at most 10 deg too: beyond is not a "
                                                         "calibration residual but a wrong file or a broken machine"};
inline constexpr InputRange kCalibrationOffsetMmRange{-100.0, 100.0, "mm",
                                                      "beyond is not a calibration residual but a wrong file or a "
                                                      "broken machine"};
inline constexpr double kMaxCalibrationRotationDeg = kCalibrationRotationDegRange.max;  // |rotation vector|

// Refuses a deviation with a component outside those ranges (NaN and inf included) or a rotation
// angle above kMaxCalibrationRotationDeg; `at` names the sample in the message. The calibration
// file's reader checks each sample with it as it is read, and create() every sample again.
Status validateCalibrationDeviation(const CalibrationDeviation& deviation, const std::string& at);

// Angles startDeg + i * stepDeg, i = 0 .. count-1.
struct AngleGrid {
  double startDeg = 0.0;
  double stepDeg = 1.0;
  int count = 0;
  double angleDeg(int i) const { return startDeg + stepDeg * i; }
  double endDeg() const { return angleDeg(count - 1); }
};

// Where a pose falls in the grid: the four neighbours and their bilinear weights. Exposed so that
// tests can check the O(1) lookup and callers can report which samples were used.
struct CalibrationCell {
  int primary0, primary1;      // indices; primary1 == 0 when the cell wraps across +-180
  int secondary0, secondary1;
  double primaryFraction;      // weight of primary1, in [0, 1]
  double secondaryFraction;    // weight of secondary1, in [0, 1]
  bool clamped;                // the pose lies outside the grid and the edge values were used
};

class CalibrationTable {
 public:
  // samples[secondaryIndex * primary.count + primaryIndex]. Rejects (InvalidArgument): counts
  // < 2, non-finite or non-positive steps, primary outside [-180, 180] or spanning more than 360,
  // secondary outside [-90, 90], a sample count that does not match, non-finite or implausibly
  // large deviations, and a grid holding both -180 and 180 with different values there (the
  // same pose; averaging the two would hide a measurement error).
  static Result<CalibrationTable> create(const AngleGrid& primary, const AngleGrid& secondary,
                                         std::vector<CalibrationDeviation> samples,
                                         std::string description = "");

  const AngleGrid& primaryGrid() const { return primary_; }
  const AngleGrid& secondaryGrid() const { return secondary_; }
  // True when count * step == 360: the cell after the last primary sample joins the first.
  bool primaryWraps() const { return primaryWraps_; }
  const std::vector<CalibrationDeviation>& samples() const { return samples_; }
  const CalibrationDeviation& sample(int primaryIndex, int secondaryIndex) const {
    return samples_[static_cast<size_t>(secondaryIndex) * primary_.count + primaryIndex];
  }
  const std::string& description() const { return description_; }
  // Whether the angles lie inside the calibrated range (outside, interpolate() holds the edge).
  bool covers(double primaryDeg, double secondaryDeg) const;

  // O(1): the cell index comes from one multiplication per axis, no search. Angles within 1e-9
  // of a grid line snap to it, so a sample's own angles return exactly that sample. Angles must
  // be finite (a NaN gives the first cell; the C-arm model rejects such poses first).
  // Both are inline (below): they run inside the per-frame update, where a call boundary and a
  // struct returned through memory cost a measurable share of the 0.1 us budget.
  inline CalibrationCell locate(double primaryDeg, double secondaryDeg) const;
  inline CalibrationDeviation interpolate(double primaryDeg, double secondaryDeg) const;

 private:
  CalibrationTable() = default;  // only create() makes tables, so every table is valid
  AngleGrid primary_;
  AngleGrid secondary_;
  double primaryInvStep_ = 1.0;  // multiplications instead of divisions in locate()
  double secondaryInvStep_ = 1.0;
  bool primaryWraps_ = false;
  std::vector<CalibrationDeviation> samples_;
  std::string description_;
};

namespace detail {

inline constexpr double kCalibrationAngleTolDeg = 1e-9;  // angles closer are the same grid line

// Grid coordinate (angle - start) / step, snapped to an integer within the angle tolerance so that
// a sample's own angles give exactly that sample. Bounded to +-1e9 cells (NaN to 0) so that the
// integer conversions stay defined.
inline double gridCoordinate(double angleDeg, const AngleGrid& g, double invStep) {
  double t = (angleDeg - g.startDeg) * invStep;
  if (!(std::abs(t) < 1e9)) t = std::isnan(t) ? 0.0 : std::copysign(1e9, t);
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: (t + k) - k rounds to an integer
  const double r = (t + kRound) - kRound;
  return std::abs(t - r) * g.stepDeg < kCalibrationAngleTolDeg ? r : t;
}

// Non-wrapping axis: clamp to the grid; the last cell is closed on the right (fraction 1).
inline void locateClamped(double t, int count, int& i0, int& i1, double& frac, bool& clamped) {
  if (t < 0.0 || t > count - 1) {
    clamped = true;
    t = t < 0.0 ? 0.0 : static_cast<double>(count - 1);
  }
  i0 = static_cast<int>(t);  // t >= 0: truncation is floor
  i0 = i0 > count - 2 ? count - 2 : i0;
  i1 = i0 + 1;
  frac = t - i0;
}

}  // namespace detail

CalibrationCell CalibrationTable::locate(double primaryDeg, double secondaryDeg) const {
  CalibrationCell c{};
  double tp = detail::gridCoordinate(primaryDeg, primary_, primaryInvStep_);
  if (primaryWraps_) {
    const double n = primary_.count;
    if (tp < 0.0 || tp >= n) {  // into [0, n); rare: only angles before the grid start
      tp -= n * std::floor(tp / n);
      if (tp >= n) tp = 0.0;
    }
    c.primary0 = static_cast<int>(tp);
    c.primary1 = c.primary0 + 1 == primary_.count ? 0 : c.primary0 + 1;
    c.primaryFraction = tp - c.primary0;
  } else {
    detail::locateClamped(tp, primary_.count, c.primary0, c.primary1, c.primaryFraction, c.clamped);
  }
  detail::locateClamped(detail::gridCoordinate(secondaryDeg, secondary_, secondaryInvStep_), secondary_.count,
                        c.secondary0, c.secondary1, c.secondaryFraction, c.clamped);
  return c;
}

CalibrationDeviation CalibrationTable::interpolate(double primaryDeg, double secondaryDeg) const {
  const CalibrationCell c = locate(primaryDeg, secondaryDeg);
  const double fp = c.primaryFraction, fs = c.secondaryFraction;
  // Weights that are exactly 1 and 0 at a sample, so the sample comes back bit for bit.
  const double w00 = (1.0 - fp) * (1.0 - fs), w10 = fp * (1.0 - fs);
  const double w01 = (1.0 - fp) * fs, w11 = fp * fs;
  const CalibrationDeviation& s00 = sample(c.primary0, c.secondary0);
  const CalibrationDeviation& s10 = sample(c.primary1, c.secondary0);
  const CalibrationDeviation& s01 = sample(c.primary0, c.secondary1);
  const CalibrationDeviation& s11 = sample(c.primary1, c.secondary1);
  CalibrationDeviation d;
  d.rotationDeg = w00 * s00.rotationDeg + w10 * s10.rotationDeg + w01 * s01.rotationDeg + w11 * s11.rotationDeg;
  d.sourceOffsetMm = w00 * s00.sourceOffsetMm + w10 * s10.sourceOffsetMm + w01 * s01.sourceOffsetMm +
                     w11 * s11.sourceOffsetMm;
  d.detectorOffsetMm = w00 * s00.detectorOffsetMm + w10 * s10.detectorOffsetMm +
                       w01 * s01.detectorOffsetMm + w11 * s11.detectorOffsetMm;
  return d;
}

}  // namespace af::geometry

// Point picking by accumulated opacity (seed 002, after Danskin and Hanrahan): a ray from the
// eye through a pixel is traced front to back through the classified volume and stops where the
// accumulated opacity first exceeds a user threshold; samples whose own opacity is below a
// second threshold count as zero, so faint haze in the lumen does not stop it.
//
// Sample k at t_k = t0 + (k + 1/2) h stands for the segment [t0 + k h, t0 + (k + 1) h] with the
// extinction tau_k of its midpoint value; its opacity is alpha_k = 1 - exp(-tau_k h), and
// A <- A + (1 - A) alpha_k. The hit is where A crosses the threshold T inside the segment that
// makes it cross: t0 + k h + ln((1 - A) / (1 - T)) / tau_k (exact for the piecewise-constant
// field the samples define). t0 is where the ray enters the grid (or the near distance).
// Where the wall's extinction rises to tau_wall, the pick lies about ln(1 / (1 - T)) / tau_wall
// beyond the rise along the ray: with the angioscopy preset (3 per mm across 30-70 % of the
// contrast) on a wall blurred by 0.25 mm, T = 0.3 puts it 0.1 mm beyond the half-maximum wall at
// normal incidence and within 0.01 mm of it at 65 degrees; T = 0.5 0.23 and 0.07 mm.
#pragma once

#include "angioscopy/opacity_field.h"
#include "core/input_range.h"
#include "core/math.h"

namespace af::angioscopy {

struct PickSettings {
  double opacityThreshold = 0.5;        // (0, 1): stop when the accumulated opacity exceeds it
  double sampleOpacityThreshold = 0.0;  // [0, 1): samples whose own opacity is below it count as zero
  double stepMm = 0.0;                  // > 0; 0: an eighth of the volume's smallest spacing
  double maxDistanceMm = 1e4;
};
// The ranges a user gives (docs/INPUT_RANGES.md; `pick --opacity-threshold`, `--sample-threshold`,
// `--step-mm`, `--max-distance-mm`).
inline constexpr InputRange kPickOpacityThresholdRange{1e-6, 1.0 - 1e-6, "",
                                                       "an accumulated opacity: 0 stops at the eye, 1 is never reached"};
inline constexpr InputRange kPickSampleThresholdRange{0.0, 1.0 - 1e-6, "",
                                                      "a sample's own opacity: 0 counts every sample, 1 none"};
inline constexpr InputRange kPickStepMmRange{1e-4, 10.0, "mm",
                                             "a tenth of a micrometre to a centimetre; the default is an eighth of a "
                                             "voxel"};
inline constexpr InputRange kPickMaxDistanceMmRange{1e-3, 1e6, "mm", "a micrometre to a kilometre along the ray"};
// Ranges checked: thresholds in (0, 1) and [0, 1), step in kPickStepMmRange (or 0), distance in
// (0, 1e6] mm.
Status validatePickSettings(const PickSettings& settings);

struct PickResult {
  bool hit = false;
  Vec3 pointMm{0.0};        // world mm (valid when hit)
  double distanceMm = 0.0;  // from the ray's origin along its unit direction
  double accumulatedOpacity = 0.0;  // at the hit, or at the ray's end
  double value = 0.0;       // interpolated physical value at the hit
  Vec3 normal{0.0};         // unit surface normal at the hit, facing the ray (0 where the gradient vanishes)
  int64_t samples = 0;
};

// originMm + t direction (direction need not be unit), starting at t = nearMm.
Result<PickResult> pickAlongRay(const OpacityField& field, const Vec3& originMm, const Vec3& direction, double nearMm,
                                const PickSettings& settings);

}  // namespace af::angioscopy

// The honest verdict of a registration (issue 15): a confidence figure in [0, 1], the evidence
// it rests on, and "confirmed" or the reason the result cannot be stood behind. An overlay that
// is wrong and looks right is the worst thing the engine can show, so a result is confirmed only
// when every piece of evidence holds:
// - converged: the finest level met its tolerances;
// - peak: the metric at the result stands above the metric at every one of 12 poses perturbed
//   by +-peakStepMm along each rigid parameter (a rotation moving points at the volume radius
//   by that much), by at least kMinPeakDrop of its value; a flat or tilted neighbourhood means
//   the optimum is not defined by the images;
// - distinct: no other local optimum of the global search, at least kDistinctMm away, scores
//   within kMinRunnerUpGap of the winner on the coarse level (two poses the metric cannot tell
//   apart: the case of plain MI on vessel-only volumes);
// - overlap: at least kMinOverlap of the samples fall inside the other volume;
// - information: MI is at least kMinShared of the smaller marginal entropy;
// - inside the search: the result did not leave the searched capture range.
// The confidence is the product of one factor per piece (each 1 when comfortably met, falling
// linearly to 0 at a clear failure), so it is low whenever one piece is weak.
//
// Thresholds, from bench_trust (docs/BENCHMARKS.md, issue 15): correct results had MI at
// 0.18-0.48 of the smaller entropy (vessel-only phantom 0.31, masked stroke T2 0.18, CT phantom
// 0.48) and peak drops of 1.7 % (CT phantom, 4.3 mm step) to 45 % (vessel-only); the wrong
// results of the pre-issue registration on vessel-only volumes had 0.035-0.17 of the entropy or
// 27-60 % overlap. A drop threshold alone cannot separate them (1.4 % for one wrong result
// against 1.7 % for a right one): it only catches optima that are not maxima.
#pragma once

#include <string>

namespace af::registration {

constexpr double kMinPeakDrop = 0.005;
constexpr double kMinRunnerUpGap = 0.01;
constexpr double kDistinctMm = 5.0;
constexpr double kMinOverlap = 0.3;
constexpr double kMinShared = 0.1;

struct VerdictEvidence {
  bool converged = false;
  double peakDrop = 0.0;       // min over the 12 perturbed poses of (value - perturbed) / |value|
  double peakStepMm = 0.0;
  double runnerUpGap = 1.0;    // (best - runner-up) / |best| on the coarse level; 1 when none
  double runnerUpDistanceMm = 0.0;
  int localSearches = 0;       // optima compared (1: no global search)
  double overlapFraction = 0.0;
  double sharedInformation = 0.0;
  bool beyondSearch = false;
};

struct RegistrationVerdict {
  bool confirmed = false;
  double confidence = 0.0;
  std::string reason;   // "confirmed", or the first failed check's name
  std::string detail;   // a sentence with the numbers, for messages
};

RegistrationVerdict judgeRegistration(const VerdictEvidence& evidence);

}  // namespace af::registration

#include "registration/verdict.h"

#include <algorithm>
#include <cstdio>

namespace af::registration {

namespace {
// 0 at `bad`, 1 at `good`, linear between.
double ramp(double x, double bad, double good) { return std::clamp((x - bad) / (good - bad), 0.0, 1.0); }
}  // namespace

RegistrationVerdict judgeRegistration(const VerdictEvidence& e) {
  RegistrationVerdict v;
  double c = 1.0;
  c *= e.converged ? 1.0 : 0.5;
  c *= ramp(e.peakDrop, 0.0, 4.0 * kMinPeakDrop);
  c *= ramp(e.runnerUpGap, 0.0, 4.0 * kMinRunnerUpGap);
  c *= ramp(e.overlapFraction, 0.1, 2.0 * kMinOverlap);
  c *= ramp(e.sharedInformation, 0.02, 2.0 * kMinShared);
  c *= e.beyondSearch ? 0.5 : 1.0;
  v.confidence = std::clamp(c, 0.0, 1.0);

  char buf[320];
  auto fail = [&](const char* reason) {
    v.reason = reason;
    v.detail = buf;
    v.confirmed = false;
  };
  if (!e.converged) {
    std::snprintf(buf, sizeof buf, "the optimizer did not converge at the finest level");
    fail("not_converged");
  } else if (e.sharedInformation < kMinShared) {
    std::snprintf(buf, sizeof buf, "the volumes share little information at the result (MI is %.1f%% of the smaller entropy, need %.0f%%)",
                  100.0 * e.sharedInformation, 100.0 * kMinShared);
    fail("weak_information");
  } else if (e.overlapFraction < kMinOverlap) {
    std::snprintf(buf, sizeof buf, "only %.0f%% of the samples overlap the other volume at the result (need %.0f%%)",
                  100.0 * e.overlapFraction, 100.0 * kMinOverlap);
    fail("low_overlap");
  } else if (e.runnerUpGap < kMinRunnerUpGap) {
    std::snprintf(buf, sizeof buf,
                  "ambiguous: another pose %.0f mm away scores within %.2f%% of the result (need %.0f%%), so the "
                  "images do not decide between them",
                  e.runnerUpDistanceMm, 100.0 * e.runnerUpGap, 100.0 * kMinRunnerUpGap);
    fail("ambiguous");
  } else if (e.peakDrop < kMinPeakDrop) {
    std::snprintf(buf, sizeof buf,
                  "weak optimum: the metric %.1f mm from the result is within %.2f%% of its value (need %.1f%%)",
                  e.peakStepMm, 100.0 * e.peakDrop, 100.0 * kMinPeakDrop);
    fail("weak_optimum");
  } else if (e.beyondSearch) {
    std::snprintf(buf, sizeof buf, "the result lies beyond the searched capture range around the start");
    fail("beyond_search_range");
  } else {
    v.confirmed = true;
    v.reason = "confirmed";
    std::snprintf(buf, sizeof buf, "confirmed (peak drop %.2f%%, runner-up gap %.2f%%)", 100.0 * e.peakDrop,
                  100.0 * e.runnerUpGap);
    v.detail = buf;
  }
  return v;
}

}  // namespace af::registration

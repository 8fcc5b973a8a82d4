// The patient-motion check (motion/motion_check.h) on a schedule in a live session, used by the
// trace tool and the viewer: every periodSeconds of session time a check of the frame on screen
// starts, and its DRRs run one at a time in runIdle(), only while the current frame period has
// room for one more step (its cost is tracked), so the live frames keep their rate. The verdict
// stays until the next check ends; the viewer shows it, the trace tool reports it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "motion/motion_check.h"

namespace af::app {

struct PhantomSession;

struct MotionVerdict {
  bool known = false;          // no check has finished yet
  bool moved = false;
  bool conclusive = true;
  std::string text;            // "still", "moved", "inconclusive: ..."
  double similarity = 0.0, displacementMm = 0.0;
  double atSeconds = 0.0;      // session time of the frame it checked
};

class MotionSchedule {
 public:
  // The volume must be placed in the C-arm's world (the registered CT or the 3DRA).
  static Result<std::unique_ptr<MotionSchedule>> create(const vk::Context& ctx, const Volume& registeredVolume,
                                                        double periodSeconds, const motion::MotionCheckOptions& options);
  // The session's CT through the registration its renderer uses.
  static Result<std::unique_ptr<MotionSchedule>> forSession(const vk::Context& ctx, const PhantomSession& session,
                                                            double periodSeconds);

  // Starts a check of this frame when one is due and none is running.
  Status offer(const Image& frame, const geometry::CarmPose& pose, double sessionSeconds);
  // Runs check steps while the next one is expected to fit in budgetMs; returns the time spent.
  Result<double> runIdle(double budgetMs);

  const MotionVerdict& verdict() const { return verdict_; }
  int checksStarted() const { return started_; }
  int checksFinished() const { return finished_; }
  double stepEstimateMs() const { return stepEstimateMs_; }
  const std::vector<double>& checkBusyMs() const { return busyMs_; }  // per finished check
  const std::vector<double>& checkLatencyS() const { return latencyS_; }  // frame to verdict, session s

 private:
  MotionSchedule() = default;

  std::unique_ptr<motion::MotionChecker> checker_;
  std::optional<motion::MotionCheckJob> job_;
  double periodSeconds_ = 2.0, nextDueSeconds_ = 0.0, jobFrameSeconds_ = 0.0, lastOfferSeconds_ = 0.0;
  double stepEstimateMs_ = 20.0;  // a 128 px DRR on lavapipe; then the largest step seen lately
  MotionVerdict verdict_;
  int started_ = 0, finished_ = 0;
  std::vector<double> busyMs_, latencyS_;
};

}  // namespace af::app

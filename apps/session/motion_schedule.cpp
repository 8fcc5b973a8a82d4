#include "apps/session/motion_schedule.h"

#include <algorithm>
#include <chrono>

#include "apps/session/phantom_session.h"

namespace af::app {

Result<std::unique_ptr<MotionSchedule>> MotionSchedule::create(const vk::Context& ctx, const Volume& registeredVolume,
                                                               double periodSeconds,
                                                               const motion::MotionCheckOptions& options) {
  if (!(periodSeconds > 0.0 && periodSeconds <= 3600.0))
    return makeError(ErrorCode::InvalidArgument, "the motion check period must be in (0, 3600] s");
  std::unique_ptr<MotionSchedule> s(new MotionSchedule());
  s->periodSeconds_ = periodSeconds;
  AF_ASSIGN(s->checker_, motion::MotionChecker::create(ctx, registeredVolume, options));
  return s;
}

Result<std::unique_ptr<MotionSchedule>> MotionSchedule::forSession(const vk::Context& ctx, const PhantomSession& session,
                                                                   double periodSeconds) {
  return create(ctx, motion::inCarmWorld(session.ct.volume, session.movingFromFixed), periodSeconds, {});
}

Status MotionSchedule::offer(const Image& frame, const geometry::CarmPose& pose, double sessionSeconds) {
  lastOfferSeconds_ = sessionSeconds;
  if (job_ || sessionSeconds < nextDueSeconds_) return {};
  AF_ASSIGN(motion::MotionCheckJob job, checker_->startCheck({motion::MotionView{pose, std::nullopt, frame}}));
  job_ = std::move(job);
  jobFrameSeconds_ = sessionSeconds;
  nextDueSeconds_ = sessionSeconds + periodSeconds_;
  ++started_;
  return {};
}

Result<double> MotionSchedule::runIdle(double budgetMs) {
  double spentMs = 0.0;
  while (job_ && spentMs + stepEstimateMs_ <= budgetMs) {
    const auto t0 = std::chrono::steady_clock::now();
    AF_TRY(job_->step());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    spentMs += ms;
    // The largest recent step, decaying slowly, so one fast step does not invite a late frame.
    stepEstimateMs_ = std::max(ms, 0.9 * stepEstimateMs_);
    if (job_->done()) {
      const motion::MotionCheckResult& r = job_->result();
      verdict_ = {true, r.moved, r.conclusive, r.verdict, r.similarity, r.displacementMm, jobFrameSeconds_};
      busyMs_.push_back(r.milliseconds);
      latencyS_.push_back(lastOfferSeconds_ - jobFrameSeconds_);
      ++finished_;
      job_.reset();
    }
  }
  return spentMs;
}

}  // namespace af::app

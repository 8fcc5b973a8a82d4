#include "motion/motion_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "registration/target_error.h"

namespace af::motion {

namespace {

constexpr int kTargetPointsPerAxis = 8;
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Volume inCarmWorld(Volume volume, const Mat4& movingFromFixed) {
  volume.setWorldFromVoxel(glm::inverse(movingFromFixed) * volume.worldFromVoxel());
  return volume;
}

Status validateMotionCheckOptions(const MotionCheckOptions& o) {
  AF_TRY(checkRange(o.checkSizePx, kCheckSizePxRange, "check size"));
  AF_TRY(checkRange(o.drrStepMm, kMotionDrrStepMmRange, "DRR step"));
  if (!(o.smoothingPx >= 0.0 && o.smoothingPx <= 8.0))
    return makeError(ErrorCode::InvalidArgument, "smoothing must be in [0, 8] px");
  AF_TRY(checkRange(o.movedThresholdMm, kMovedThresholdMmRange, "moved threshold"));
  if (!(o.minSimilarity >= -1.0 && o.minSimilarity < 1.0))
    return makeError(ErrorCode::InvalidArgument, "the minimum similarity must be in [-1, 1)");
  return {};
}

Result<std::unique_ptr<MotionChecker>> MotionChecker::create(const vk::Context& ctx, const Volume& volume,
                                                             const MotionCheckOptions& options) {
  AF_TRY(validateMotionCheckOptions(options));
  std::unique_ptr<MotionChecker> c(new MotionChecker());
  c->options_ = options;
  AF_ASSIGN(DrrModel model, DrrModel::create(ctx, volume, options.drrStepMm, options.attenuation));
  c->model_ = std::make_unique<DrrModel>(std::move(model));
  c->points_ = registration::targetPointsInFixed(volume, kTargetPointsPerAxis);
  Vec3 lo, hi;
  volume.worldBounds(lo, hi);
  c->centreMm_ = 0.5 * (lo + hi);
  return c;
}

Result<std::vector<AnalysedView>> MotionChecker::analyse(const std::vector<MotionView>& views, int sizePx) const {
  if (views.empty() || views.size() > 2)
    return makeError(ErrorCode::InvalidArgument, "the motion check takes one or two views");
  std::vector<AnalysedView> out;
  for (size_t v = 0; v < views.size(); ++v) {
    auto a = analyseView(views[v], sizePx, options_.smoothingPx);
    if (!a.ok()) return a.error().withContext("view " + std::to_string(v + 1));
    out.push_back(std::move(a).value());
  }
  return out;
}

Result<std::vector<double>> MotionChecker::similarityAt(const std::vector<MotionView>& views, const Mat4& patientMotion,
                                                        int sizePx) const {
  AF_ASSIGN(const std::vector<AnalysedView> analysed, analyse(views, sizePx));
  std::vector<double> out;
  for (const AnalysedView& a : analysed) {
    AF_ASSIGN(Gradients g, model_->modelAt(a, patientMotion, options_.smoothingPx));
    out.push_back(gradientCorrelation(a.frame, g, a.mask));
  }
  return out;
}

double MotionChecker::projectionErrorMm(const geometry::CarmGeometry& g, const Mat4& a, const Mat4& b) const {
  const Vec2 mmPerPx = g.isocenterMmPerPx();
  double sum = 0.0;
  for (const Vec3& p : points_) {
    const Vec2 d = geometry::project(g, transformPoint(a, p)).pixel - geometry::project(g, transformPoint(b, p)).pixel;
    sum += glm::length(d * mmPerPx);
  }
  return points_.empty() ? 0.0 : sum / double(points_.size());
}

double MotionChecker::targetErrorMm(const Mat4& a, const Mat4& b) const {
  double sum = 0.0;
  for (const Vec3& p : points_) sum += glm::length(transformPoint(a, p) - transformPoint(b, p));
  return points_.empty() ? 0.0 : sum / double(points_.size());
}

Result<MotionCheckJob> MotionChecker::startCheck(const std::vector<MotionView>& views) const {
  const auto t0 = std::chrono::steady_clock::now();
  MotionCheckJob job;
  job.checker_ = this;
  job.drrsAtStart_ = model_->drrCount();
  AF_ASSIGN(job.analysed_, analyse(views, options_.checkSizePx));
  for (const AnalysedView& a : job.analysed_) {
    job.motions_.push_back(DrrModel::linearizationMotions(a, Mat4(1.0), true));
    job.images_.emplace_back();
  }
  job.result_.milliseconds = since(t0);
  return job;
}

int MotionCheckJob::stepsLeft() const {
  if (done_) return 0;
  int left = 1;  // the solve
  for (size_t v = view_; v < motions_.size(); ++v) left += int(motions_[v].size() - images_[v].size());
  return left;
}

Status MotionCheckJob::step() {
  if (done_) return {};
  const auto t0 = std::chrono::steady_clock::now();
  while (view_ < motions_.size() && images_[view_].size() == motions_[view_].size()) ++view_;
  if (view_ < motions_.size()) {
    const std::vector<Mat4>& motions = motions_[view_];
    AF_ASSIGN(Image image, checker_->model_->modelImage(analysed_[view_], motions[images_[view_].size()],
                                                         checker_->options_.smoothingPx));
    images_[view_].push_back(std::move(image));
  } else {
    AF_TRY(finish());
  }
  result_.milliseconds += since(t0);
  return {};
}

Status MotionCheckJob::finish() {
  const MotionCheckOptions& options = checker_->options_;
  const MotionFrame world = worldFrame(checker_->centreMm_);
  std::vector<LinearizedView> linearized;
  for (size_t v = 0; v < analysed_.size(); ++v) linearized.push_back(DrrModel::assemble(analysed_[v], images_[v], true));
  MotionCheckResult& r = result_;
  std::vector<StackedView> stacked;
  r.similarity = 1.0;
  for (size_t v = 0; v < analysed_.size(); ++v) {
    stacked.push_back({&linearized[v], viewFromWorldParameters(analysed_[v].axes, world)});
    ViewCheck vc;
    vc.similarity = gradientCorrelation(analysed_[v].frame, linearized[v].model, analysed_[v].mask);
    r.similarity = std::min(r.similarity, vc.similarity);
    r.views.push_back(vc);
  }
  auto step = solveMotionStep(stacked);
  if (r.similarity < options.minSimilarity || !step.ok()) {
    r.conclusive = false;
    r.moved = true;  // nothing shows that the overlay still fits
    r.verdict = "inconclusive: " + (step.ok() ? "the frame hardly resembles the DRR at its pose (gradient "
                                                "correlation " + std::to_string(r.similarity) + ", below " +
                                                std::to_string(options.minSimilarity) + ")"
                                              : step.error().message);
  } else {
    r.patientMotion = motionFromParameters(step->update, world);
    for (size_t v = 0; v < analysed_.size(); ++v) {
      r.views[v].contrast = step->contrast[v];
      r.views[v].displacementMm = checker_->projectionErrorMm(analysed_[v].geometry, r.patientMotion, Mat4(1.0));
      r.displacementMm = std::max(r.displacementMm, r.views[v].displacementMm);
    }
    r.moved = r.displacementMm >= options.movedThresholdMm;
    r.verdict = r.moved ? "moved" : "still";
  }
  r.drrs = checker_->model_->drrCount() - drrsAtStart_;
  done_ = true;
  return {};
}

Result<MotionCheckResult> MotionChecker::check(const std::vector<MotionView>& views) const {
  AF_ASSIGN(MotionCheckJob job, startCheck(views));
  while (!job.done()) AF_TRY(job.step());
  return job.result();
}

}  // namespace af::motion

#include "motion/motion_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "motion/shift_search.h"
#include "registration/target_error.h"

namespace af::motion {

namespace {

constexpr int kTargetPointsPerAxis = 8;
constexpr int kHalvings = 3;
constexpr int kExtensions = 2;  // a step may grow to 2x and 4x
// A parameter whose standard error is this many times the best of its kind is reported weak.
constexpr double kWeakRatio = 8.0;
const char* const kParameterNames[6] = {"rotation about x (right-left)", "rotation about y (posterior-anterior)",
                                        "rotation about z (inferior-superior)", "translation along x (right-left)",
                                        "translation along y (posterior-anterior)",
                                        "translation along z (inferior-superior)"};

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

MotionParameters scaled(MotionParameters p, double s) {
  for (double& v : p) v *= s;
  return p;
}

}  // namespace

Status validateMotionCheckOptions(const MotionCheckOptions& o) {
  if (!(o.checkSizePx >= 16 && o.checkSizePx <= 1024))
    return makeError(ErrorCode::InvalidArgument, "check size must be in [16, 1024] px, got " + std::to_string(o.checkSizePx));
  if (!(o.smoothingPx >= 0.0 && o.smoothingPx <= 8.0))
    return makeError(ErrorCode::InvalidArgument, "smoothing must be in [0, 8] px");
  if (!(o.movedThresholdMm > 0.0 && o.movedThresholdMm <= 50.0))
    return makeError(ErrorCode::InvalidArgument,
                     "the moved threshold must be in (0, 50] mm, got " + std::to_string(o.movedThresholdMm));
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

Result<MotionEstimate> MotionChecker::estimate(const std::vector<MotionView>& views,
                                               const MotionEstimateOptions& o) const {
  if (o.levelSizesPx.empty() || o.maxIterationsPerLevel < 1 || o.maxIterationsFinest < 1)
    return makeError(ErrorCode::InvalidArgument, "the estimate needs at least one level and one iteration");
  const auto t0 = std::chrono::steady_clock::now();
  const int drrsBefore = model_->drrCount();
  const MotionFrame world = worldFrame(centreMm_);
  MotionEstimate e;
  Mat4 motion(1.0);
  MotionStep last;
  for (size_t level = 0; level < o.levelSizesPx.size(); ++level) {
    AF_ASSIGN(const std::vector<AnalysedView> analysed, analyse(views, o.levelSizesPx[level]));
    const bool finest = level + 1 == o.levelSizesPx.size();
    auto meanSimilarity = [&](const std::vector<Gradients>& models, std::vector<double>* each) {
      double sum = 0.0;
      for (size_t v = 0; v < analysed.size(); ++v) {
        const double s = gradientCorrelation(analysed[v].frame, models[v], analysed[v].mask);
        if (each) each->push_back(s);
        sum += s;
      }
      return sum / double(analysed.size());
    };
    if (finest) {
      std::vector<Gradients> atStart;
      for (const AnalysedView& a : analysed) {
        AF_ASSIGN(Gradients g, model_->modelAt(a, Mat4(1.0), options_.smoothingPx));
        atStart.push_back(std::move(g));
      }
      meanSimilarity(atStart, &e.similarityBefore);
    }
    if (level == 0 && o.shiftSearch) {
      std::vector<Gradients> models;
      double radiusPx = 1.0;
      for (const AnalysedView& a : analysed) {
        AF_ASSIGN(Gradients g, model_->modelAt(a, motion, options_.smoothingPx));
        models.push_back(std::move(g));
        radiusPx = std::max(radiusPx, o.captureMm / std::min(a.geometry.isocenterMmPerPx().x, a.geometry.isocenterMmPerPx().y));
      }
      const ShiftSearch search = searchTranslation(analysed, models, int(std::ceil(radiusPx)));
      double gain = 0.0;
      for (size_t v = 0; v < analysed.size(); ++v) gain += search.similarityAtShift[v] - search.similarityAtZero[v];
      if (gain > 1e-4 * double(analysed.size())) {
        motion = glm::translate(Mat4(1.0), search.translationMm) * motion;
        e.startShiftMm = glm::length(search.translationMm);
      }
    }
    const int iterations = finest && o.levelSizesPx.size() > 1 ? o.maxIterationsFinest : o.maxIterationsPerLevel;
    std::vector<Image> accepted;  // the model images at `motion`, when the last step computed them
    for (int it = 0; it < iterations; ++it) {
      std::vector<LinearizedView> linearized;
      std::vector<StackedView> stacked;
      for (size_t v = 0; v < analysed.size(); ++v) {
        AF_ASSIGN(LinearizedView lin, model_->linearize(analysed[v], motion, options_.smoothingPx,
                                                        o.analyticInPlane,
                                                        accepted.empty() ? nullptr : &accepted[v]));
        linearized.push_back(std::move(lin));
      }
      accepted.clear();
      std::vector<Gradients> current;
      for (size_t v = 0; v < analysed.size(); ++v) {
        stacked.push_back({&linearized[v], viewFromWorldParameters(analysed[v].axes, world)});
        current.push_back(linearized[v].model);
      }
      auto step = solveMotionStep(stacked);
      if (!step.ok()) {
        e.verdict = "no correction: " + step.error().message;
        e.patientMotion = motion;
        e.movingFromFixed = glm::inverse(motion);
        e.drrs = model_->drrCount() - drrsBefore;
        e.milliseconds = since(t0);
        return e;
      }
      last = *step;
      ++e.iterations;
      // Accept the step if it lowers the robust cost the step minimises; else halve it (a few
      // times). A level ends when no step helps, when the relative gain is below the tolerance,
      // or when the step is below the tolerance.
      std::vector<const AnalysedView*> viewPointers;
      for (const AnalysedView& a : analysed) viewPointers.push_back(&a);
      const double cost = alignmentCost(viewPointers, current, step->residualScale);
      // The cost of a trial motion, keeping its model images for the next linearisation.
      const auto tryMotion = [&](const Mat4& trial, std::vector<Image>& images) -> Result<double> {
        std::vector<Gradients> models;
        images.clear();
        for (const AnalysedView& a : analysed) {
          AF_ASSIGN(Image image, model_->modelImage(a, trial, options_.smoothingPx));
          models.push_back(centralGradients(image));
          images.push_back(std::move(image));
        }
        return alignmentCost(viewPointers, models, step->residualScale);
      };
      // Backtracking, and extension: along a direction the views barely constrain the Gauss-
      // Newton step falls short (the linearised cost is too curved there), so a step that helps
      // is doubled while that helps more.
      MotionParameters update = step->update;
      double gain = -1.0, best = cost;
      std::vector<Image> images;
      for (int h = 0; h <= kHalvings && gain < 0.0; ++h, update = scaled(update, 0.5)) {
        const Mat4 trial = motionFromParameters(update, world) * motion;
        AF_ASSIGN(const double after, tryMotion(trial, images));
        if (after <= cost) motion = trial, best = after, gain = (cost - after) / std::max(cost, 1e-300), accepted = images;
        if (gain >= 0.0 && h == 0) {
          const Mat4 base = motion;
          for (int x = 1; x <= kExtensions; ++x) {
            const Mat4 longer = motionFromParameters(scaled(update, double(1 << x) - 1.0), world) * base;
            AF_ASSIGN(const double further, tryMotion(longer, images));
            if (!(further < best)) break;
            motion = longer, best = further, gain = (cost - further) / std::max(cost, 1e-300), accepted = images;
          }
        }
      }
      // The step's size where it matters: how far it moves the projection at the isocentre.
      double stepMm = 0.0;
      for (const AnalysedView& a : analysed)
        stepMm = std::max(stepMm, projectionErrorMm(a.geometry, motionFromParameters(step->update, world), Mat4(1.0)));
      if (gain < o.costTolerance || stepMm < o.toleranceMm) {
        if (finest) e.converged = true;
        break;
      }
    }
  }
  AF_ASSIGN(const std::vector<AnalysedView> finestViews, analyse(views, o.levelSizesPx.back()));
  double minAfter = 1.0;
  for (const AnalysedView& a : finestViews) {
    AF_ASSIGN(Gradients g, model_->modelAt(a, motion, options_.smoothingPx));
    e.similarityAfter.push_back(gradientCorrelation(a.frame, g, a.mask));
    minAfter = std::min(minAfter, e.similarityAfter.back());
  }
  e.patientMotion = motion;
  e.movingFromFixed = glm::inverse(motion);
  e.standardError = last.standardError;
  for (int kind = 0; kind < 2; ++kind) {
    double best = INFINITY;
    for (int j = 3 * kind; j < 3 * kind + 3; ++j) best = std::min(best, last.standardError[size_t(j)]);
    for (int j = 3 * kind; j < 3 * kind + 3; ++j)
      if (last.standardError[size_t(j)] > kWeakRatio * best) e.weakDirections.push_back(kParameterNames[j]);
  }
  const bool inCapture = translationMm(motion) <= o.captureMm && rotationDeg(motion) <= o.captureDeg;
  e.confidence = std::clamp((minAfter - o.minSimilarity) / (1.0 - o.minSimilarity), 0.0, 1.0) *
                 (e.converged ? 1.0 : 0.5) * (inCapture ? 1.0 : 0.0);
  if (!inCapture)
    e.verdict = "the correction leaves the capture range (" + std::to_string(translationMm(motion)) + " mm, " +
                std::to_string(rotationDeg(motion)) + " deg)";
  else if (!e.converged)
    e.verdict = "not converged after " + std::to_string(e.iterations) + " iterations";
  else if (minAfter < o.minSimilarity)
    e.verdict = "the corrected DRR still differs from the frame (gradient correlation " + std::to_string(minAfter) +
                ", below " + std::to_string(o.minSimilarity) + ")";
  else
    e.verdict = "confirmed";
  e.drrs = model_->drrCount() - drrsBefore;
  e.milliseconds = since(t0);
  return e;
}

}  // namespace af::motion

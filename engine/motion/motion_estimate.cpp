// MotionChecker::estimate: the rigid correction over a resolution pyramid (motion_check.h).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "motion/motion_check.h"
#include "motion/shift_search.h"

namespace af::motion {

namespace {

constexpr int kHalvings = 3;
constexpr int kExtensions = 2;  // a step may grow to 2x and 4x
// A parameter whose standard error is this many times the best of its kind is reported weak.
constexpr double kWeakRatio = 8.0;
const char* const kParameterNames[6] = {"rotation about x (right-left)", "rotation about y (posterior-anterior)",
                                        "rotation about z (inferior-superior)", "translation along x (right-left)",
                                        "translation along y (posterior-anterior)",
                                        "translation along z (inferior-superior)"};

MotionParameters scaled(MotionParameters p, double s) {
  for (double& v : p) v *= s;
  return p;
}

// One level of the pyramid: the views at its size and the model that renders them.
struct Level {
  const DrrModel& model;
  const std::vector<AnalysedView>& views;
  double smoothingPx;
  MotionFrame world;

  std::vector<const AnalysedView*> pointers() const {
    std::vector<const AnalysedView*> p;
    for (const AnalysedView& a : views) p.push_back(&a);
    return p;
  }
  Result<std::vector<Gradients>> models(const Mat4& motion) const {
    std::vector<Gradients> out;
    for (const AnalysedView& a : views) {
      AF_ASSIGN(Gradients g, model.modelAt(a, motion, smoothingPx));
      out.push_back(std::move(g));
    }
    return out;
  }
  // The robust cost at a motion, keeping its model images for the next linearisation.
  Result<double> costAt(const Mat4& motion, double residualScale, std::vector<Image>& images) const {
    std::vector<Gradients> gradients;
    images.clear();
    for (const AnalysedView& a : views) {
      AF_ASSIGN(Image image, model.modelImage(a, motion, smoothingPx));
      gradients.push_back(centralGradients(image));
      images.push_back(std::move(image));
    }
    return alignmentCost(pointers(), gradients, residualScale);
  }
};

// The translation the image-shift search finds, composed onto motion when it helps.
Result<double> startFromShiftSearch(const Level& level, double captureMm, Mat4& motion) {
  AF_ASSIGN(const std::vector<Gradients> models, level.models(motion));
  double radiusPx = 1.0;
  for (const AnalysedView& a : level.views)
    radiusPx = std::max(radiusPx, captureMm / std::min(a.geometry.isocenterMmPerPx().x, a.geometry.isocenterMmPerPx().y));
  const ShiftSearch search = searchTranslation(level.views, models, int(std::ceil(radiusPx)));
  double gain = 0.0;
  for (size_t v = 0; v < level.views.size(); ++v) gain += search.similarityAtShift[v] - search.similarityAtZero[v];
  if (!(gain > 1e-4 * double(level.views.size()))) return 0.0;
  motion = glm::translate(Mat4(1.0), search.translationMm) * motion;
  return glm::length(search.translationMm);
}

struct StepOutcome {
  MotionStep step;
  double relativeGain = -1.0;  // of the robust cost; < 0: no trial lowered it
};

// One Gauss-Newton step from motion: solve, then accept it if it lowers the robust cost the
// step minimises, else halve it (a few times); a full step that helps is doubled while that
// helps more (along a direction the views barely constrain the step falls short: the linearised
// cost is too curved there). `accepted` holds the model images at the new motion.
Result<StepOutcome> gaussNewtonStep(const Level& level, bool analyticInPlane, Mat4& motion, std::vector<Image>& accepted) {
  std::vector<LinearizedView> linearized;
  for (size_t v = 0; v < level.views.size(); ++v) {
    AF_ASSIGN(LinearizedView lin, level.model.linearize(level.views[v], motion, level.smoothingPx, analyticInPlane,
                                                        accepted.empty() ? nullptr : &accepted[v]));
    linearized.push_back(std::move(lin));
  }
  accepted.clear();
  std::vector<StackedView> stacked;
  std::vector<Gradients> current;
  for (size_t v = 0; v < level.views.size(); ++v) {
    stacked.push_back({&linearized[v], viewFromWorldParameters(level.views[v].axes, level.world)});
    current.push_back(linearized[v].model);
  }
  StepOutcome out;
  AF_ASSIGN(out.step, solveMotionStep(stacked));
  const double cost = alignmentCost(level.pointers(), current, out.step.residualScale);
  double best = cost;
  MotionParameters update = out.step.update;
  std::vector<Image> images;
  for (int h = 0; h <= kHalvings && out.relativeGain < 0.0; ++h, update = scaled(update, 0.5)) {
    const Mat4 trial = motionFromParameters(update, level.world) * motion;
    AF_ASSIGN(const double after, level.costAt(trial, out.step.residualScale, images));
    if (after > cost) continue;
    motion = trial, best = after, accepted = images;
    out.relativeGain = (cost - after) / std::max(cost, 1e-300);
    if (h > 0) break;
    const Mat4 base = motion;
    for (int x = 1; x <= kExtensions; ++x) {
      const Mat4 longer = motionFromParameters(scaled(update, double(1 << x) - 1.0), level.world) * base;
      AF_ASSIGN(const double further, level.costAt(longer, out.step.residualScale, images));
      if (!(further < best)) break;
      motion = longer, best = further, accepted = images;
      out.relativeGain = (cost - further) / std::max(cost, 1e-300);
    }
  }
  return out;
}

void judge(MotionEstimate& e, double minAfter, const MotionEstimateOptions& o) {
  for (int kind = 0; kind < 2; ++kind) {
    double best = INFINITY;
    for (int j = 3 * kind; j < 3 * kind + 3; ++j) best = std::min(best, e.standardError[size_t(j)]);
    for (int j = 3 * kind; j < 3 * kind + 3; ++j)
      if (e.standardError[size_t(j)] > kWeakRatio * best) e.weakDirections.push_back(kParameterNames[j]);
  }
  const Mat4& m = e.patientMotion;
  const bool inCapture = translationMm(m) <= o.captureMm && rotationDeg(m) <= o.captureDeg;
  const bool verified = translationMm(m) <= o.verifiedMm && rotationDeg(m) <= o.verifiedDeg;
  e.confidence = std::clamp((minAfter - o.minSimilarity) / (1.0 - o.minSimilarity), 0.0, 1.0) *
                 (e.converged ? 1.0 : 0.5) * (verified ? 1.0 : 0.5) * (inCapture ? 1.0 : 0.0);
  if (!inCapture)
    e.verdict = "the correction leaves the capture range (" + std::to_string(translationMm(m)) + " mm, " +
                std::to_string(rotationDeg(m)) + " deg)";
  else if (!e.converged)
    e.verdict = "not converged after " + std::to_string(e.iterations) + " iterations";
  else if (!verified)
    e.verdict = "beyond the verified range (" + std::to_string(translationMm(m)) + " mm, " + std::to_string(rotationDeg(m)) +
                " deg; verified up to " + std::to_string(o.verifiedMm) + " mm and " + std::to_string(o.verifiedDeg) + " deg)";
  else if (minAfter < o.minSimilarity)
    e.verdict = "the corrected DRR still differs from the frame (gradient correlation " + std::to_string(minAfter) +
                ", below " + std::to_string(o.minSimilarity) + ")";
  else
    e.verdict = "confirmed";
}

}  // namespace

Result<MotionEstimate> MotionChecker::estimate(const std::vector<MotionView>& views,
                                               const MotionEstimateOptions& o) const {
  if (o.levelSizesPx.empty() || o.maxIterationsPerLevel < 1 || o.maxIterationsFinest < 1)
    return makeError(ErrorCode::InvalidArgument, "the estimate needs at least one level and one iteration");
  const auto t0 = std::chrono::steady_clock::now();
  const int drrsBefore = model_->drrCount();
  MotionEstimate e;
  Mat4 motion(1.0);
  const auto finish = [&]() {
    e.patientMotion = motion;
    e.movingFromFixed = glm::inverse(motion);
    e.drrs = model_->drrCount() - drrsBefore;
    e.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (size_t l = 0; l < o.levelSizesPx.size(); ++l) {
    AF_ASSIGN(const std::vector<AnalysedView> analysed, analyse(views, o.levelSizesPx[l]));
    const Level level{*model_, analysed, options_.smoothingPx, worldFrame(centreMm_)};
    const bool finest = l + 1 == o.levelSizesPx.size();
    if (finest) {
      AF_ASSIGN(const std::vector<Gradients> atStart, level.models(Mat4(1.0)));
      for (size_t v = 0; v < analysed.size(); ++v)
        e.similarityBefore.push_back(gradientCorrelation(analysed[v].frame, atStart[v], analysed[v].mask));
    }
    if (l == 0 && o.shiftSearch) {
      AF_ASSIGN(e.startShiftMm, startFromShiftSearch(level, o.captureMm, motion));
    }
    const int iterations = finest && o.levelSizesPx.size() > 1 ? o.maxIterationsFinest : o.maxIterationsPerLevel;
    std::vector<Image> accepted;
    for (int it = 0; it < iterations; ++it) {
      auto outcome = gaussNewtonStep(level, o.analyticInPlane, motion, accepted);
      if (!outcome.ok()) {
        if (outcome.error().code != ErrorCode::NumericalFailure) return outcome.error();
        e.verdict = "no correction: " + outcome.error().message;
        finish();
        return e;
      }
      ++e.iterations;
      e.standardError = outcome->step.standardError;
      // The step's size where it matters: how far it moves the projection at the isocentre.
      double stepMm = 0.0;
      for (const AnalysedView& a : analysed)
        stepMm = std::max(stepMm, projectionErrorMm(a.geometry, motionFromParameters(outcome->step.update, level.world),
                                                    Mat4(1.0)));
      if (outcome->relativeGain < o.costTolerance || stepMm < o.toleranceMm) {
        e.converged = finest;
        break;
      }
    }
    if (finest) {
      // The last accepted step rendered the model at `motion` already; else render it.
      std::vector<Gradients> after;
      if (accepted.size() == analysed.size()) {
        for (const Image& image : accepted) after.push_back(centralGradients(image));
      } else {
        AF_ASSIGN(after, level.models(motion));
      }
      for (size_t v = 0; v < analysed.size(); ++v)
        e.similarityAfter.push_back(gradientCorrelation(analysed[v].frame, after[v], analysed[v].mask));
    }
  }
  finish();
  judge(e, *std::min_element(e.similarityAfter.begin(), e.similarityAfter.end()), o);
  return e;
}

}  // namespace af::motion

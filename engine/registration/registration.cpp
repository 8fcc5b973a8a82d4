#include "registration/registration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <utility>

#include "registration/global_search.h"
#include "registration/level_metric.h"
#include "registration/powell.h"
#include "registration/pyramid.h"
#include "registration/quadratic_polish.h"
#include "registration/rigid_parameters.h"
#include "registration/target_error.h"
#include "vk/context.h"

namespace af::registration {

namespace {

// Cost of an evaluation that failed for lack of overlap: worse than any real one (-MI <= 0,
// -NMI <= -1), finite so that Brent's parabolic steps stay defined.
constexpr double kNoOverlapCost = 1.0;
// At a genuine alignment each image explains a good part of the other: MI is a sizeable share of
// the smaller marginal entropy (0.2-0.5 on the phantoms and brain MR). Below this share the
// result is not a registration (e.g. a field of view that does not show the anatomy at all).
constexpr double kMinSharedInformation = 0.02;
constexpr int kPolishRounds = 3;

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double smallestSpacing(const Volume& v) {
  const Vec3 s = v.spacingMm();
  return std::min({s.x, s.y, s.z});
}

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * fraction);
  return buf;
}

}  // namespace

Result<PreAlignment> preAlignmentFromName(const std::string& name) {
  if (name == "none") return PreAlignment::None;
  if (name == "com") return PreAlignment::CentreOfMass;
  if (name == "auto") return PreAlignment::Auto;
  return makeError(ErrorCode::InvalidArgument, "pre-alignment '" + name + "' is not one of none, com, auto");
}

const char* preAlignmentName(PreAlignment p) {
  return p == PreAlignment::None ? "none" : (p == PreAlignment::CentreOfMass ? "com" : "auto");
}

Status validateRegistrationOptions(const RegistrationOptions& o) {
  AF_TRY(checkRange(o.bins, kHistogramBinsRange, "--bins"));
  AF_TRY(checkRange(o.levels, kPyramidLevelsRange, "--levels"));
  AF_TRY(checkRange(double(o.maxSamplesPerLevel), kSamplesPerLevelRange, "--samples"));
  if (!(o.minOverlapFraction > 0.0 && o.minOverlapFraction <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "minimum overlap fraction must be in (0, 1]");
  if (!(o.toleranceMm > 0.0) || !(o.relativeTolerance > 0.0) || o.maxIterationsPerLevel < 1 ||
      o.maxEvaluationsPerLevel < 10)
    return makeError(ErrorCode::InvalidArgument, "optimizer tolerances and limits must be positive");
  if (!(o.polishStepVoxels > 0.0 && o.polishStepVoxels <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "the polish stencil must be in (0, 1] voxel");
  AF_TRY(checkRange(o.searchRotationDeg, kSearchRotationDegRange, "--search-deg"));
  AF_TRY(checkRange(o.searchTranslationMm, kSearchTranslationMmRange, "--search-mm"));
  if (o.localSearches < 0 || o.localSearches > 32)
    return makeError(ErrorCode::InvalidArgument, "the global search needs 0..32 local searches, got " +
                                                     std::to_string(o.localSearches));
  if (!(o.peakStepMm >= 0.0 && o.peakStepMm <= 50.0))
    return makeError(ErrorCode::InvalidArgument, "the verdict's perturbation must be in [0, 50] mm (0: automatic)");
  if (!allFinite(o.initialMovingFromFixed) || orthonormalityError(o.initialMovingFromFixed) > 1e-6 ||
      glm::determinant(Mat3(o.initialMovingFromFixed)) < 0.0)
    return makeError(ErrorCode::InvalidArgument, "the initial transform is not rigid (rotation + translation)");
  return {};
}

Status validateRegistrationInputs(const Volume& fixed, const Volume& moving, const std::string& fixedName,
                                  const std::string& movingName) {
  const Volume* volumes[2] = {&fixed, &moving};
  const std::string* names[2] = {&fixedName, &movingName};
  for (int i = 0; i < 2; ++i) {
    const Volume& v = *volumes[i];
    const std::string& name = *names[i];
    const Dims3& d = v.dims();
    if (d.x < 4 || d.y < 4 || d.z < 4)
      return makeError(ErrorCode::InvalidArgument, name + ": a " + std::to_string(d.x) + " x " + std::to_string(d.y) +
                                                       " x " + std::to_string(d.z) +
                                                       " grid is not a 3-D volume (need at least 4 voxels per axis)");
    AF_TRY(validateWorldFromVoxel(v.worldFromVoxel(), name));
    if (v.hasNonFinite()) return makeError(ErrorCode::NumericalFailure, name + ": the volume holds NaN or inf voxels");
    const ValueRange r = v.valueRange();
    if (!(r.max > r.min))
      return makeError(ErrorCode::NumericalFailure,
                       name + ": the volume is constant (every voxel " + std::to_string(r.min) +
                           "), so mutual information is undefined");
  }
  return {};
}

Vec3 intensityCentreOfMass(const Volume& v) {
  const double floorValue = v.valueRange().min;
  const Dims3& d = v.dims();
  Vec3 sum(0.0);
  double weight = 0.0;
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i) {
        const double w = v.valueAt(i, j, k) - floorValue;
        sum += w * Vec3(double(i), double(j), double(k));
        weight += w;
      }
  if (!(weight > 0.0)) return v.centerWorld();
  return transformPoint(v.worldFromVoxel(), sum / weight);
}


namespace {

struct SamplingMasks {
  Volume fixed, moving;  // empty: sample everywhere
  std::string fixedKind = "none", movingKind = "none";
  double fixedFraction = 1.0, movingFraction = 1.0;
};

Result<SamplingMasks> chooseMasks(const Volume& fixed, const Volume& moving, const RegistrationOptions& o) {
  SamplingMasks m;
  const Volume* given[2] = {o.fixedMask, o.movingMask};
  const Volume* images[2] = {&fixed, &moving};
  Volume* out[2] = {&m.fixed, &m.moving};
  std::string* kinds[2] = {&m.fixedKind, &m.movingKind};
  double* fractions[2] = {&m.fixedFraction, &m.movingFraction};
  const char* names[2] = {"fixed", "moving"};
  for (int i = 0; i < 2; ++i) {
    if (given[i]) {
      AF_ASSIGN(*out[i], maskForImage(*given[i], *images[i], std::string("the ") + names[i] + " mask",
                                      std::string("the ") + names[i] + " volume"));
      *kinds[i] = "file";
    } else if (o.automaticMasks) {
      *out[i] = automaticForegroundMask(*images[i]);
      if (out[i]->voxelCount() > 0) *kinds[i] = "automatic";
    }
    if (out[i]->voxelCount() > 0) *fractions[i] = double(maskVoxelCount(*out[i])) / double(out[i]->voxelCount());
  }
  return m;
}

// The metric's value where the images share nothing (MI 0, NMI 1): gaps and drops are measured
// above it, so that they mean the same for both metrics.
double noInformationValue(MetricKind kind) { return kind == MetricKind::MutualInformation ? 0.0 : 1.0; }

}  // namespace

Result<RegistrationResult> registerRigid(const Volume& fixed, const Volume& moving, const RegistrationOptions& o,
                                         const vk::Context* ctx, const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  AF_TRY(validateRegistrationOptions(o));
  AF_TRY(validateRegistrationInputs(fixed, moving));
  AF_ASSIGN(const SamplingMasks masks, chooseMasks(fixed, moving, o));
  const int levelCount = o.levels > 0 ? o.levels : automaticLevelCount(fixed.dims(), moving.dims());
  AF_ASSIGN(std::vector<Volume> fixedPyramid, buildPyramid(fixed, levelCount));
  AF_ASSIGN(std::vector<Volume> movingPyramid, buildPyramid(moving, levelCount));
  std::vector<Volume> fixedMaskPyramid, movingMaskPyramid;  // averages: > 0 where any fine voxel is in
  if (masks.fixed.voxelCount() > 0) {
    AF_ASSIGN(fixedMaskPyramid, buildPyramid(masks.fixed, levelCount));
  }
  if (masks.moving.voxelCount() > 0) {
    AF_ASSIGN(movingMaskPyramid, buildPyramid(masks.moving, levelCount));
  }

  HistogramSpec spec;
  spec.bins = o.bins;
  spec.fixedRange = fixed.valueRange();
  spec.movingRange = moving.valueRange();
  spec.minOverlapFraction = o.minOverlapFraction;
  LevelMetricSetup setup;
  setup.kind = o.metric;
  setup.minOverlapFraction = o.minOverlapFraction;
  setup.maxSamples = o.maxSamplesPerLevel;
  setup.samplingSeed = o.samplingSeed;
  // The moving grid is sampled only by the symmetric metric's inverse half: a moving mask turns
  // it on when it is the only mask (a whole-head fixed volume against a vessel-only moving one);
  // with both masked, the forward half already samples where the fixed volume shows something.
  setup.symmetric = o.symmetric || (!movingMaskPyramid.empty() && (fixedMaskPyramid.empty() || o.movingMask));
  setup.allSamples = o.sampleCounting == RegistrationOptions::SampleCounting::AllSamples ||
                     (o.sampleCounting == RegistrationOptions::SampleCounting::Auto &&
                      (!fixedMaskPyramid.empty() || !movingMaskPyramid.empty()));
  setup.cpuThreads = o.cpuThreads;

  RegistrationResult result;
  result.metric = o.metric;
  // The context the metric uses (RegistrationOptions::metricBackend): none on a CPU device in Auto.
  const vk::Context* metricContext =
      ctx && (o.metricBackend == RegistrationOptions::MetricBackend::Device || !ctx->isCpuDevice()) ? ctx : nullptr;
  result.backend = "cpu";
  result.fixedMask = masks.fixedKind;
  result.movingMask = masks.movingKind;
  result.fixedMaskFraction = masks.fixedFraction;
  result.movingMaskFraction = masks.movingFraction;
  result.symmetricUsed = setup.symmetric;
  result.allSamplesUsed = setup.allSamples;
  RigidParametrization param;
  param.centerMm = fixed.centerWorld();
  {
    Vec3 lo, hi;
    fixed.worldBounds(lo, hi);
    param.radiusMm = std::max(1.0, 0.5 * (hi - lo).x + 0.5 * (hi - lo).y + 0.5 * (hi - lo).z) / 3.0;
  }
  const double finestSpacing = smallestSpacing(fixedPyramid[0]);
  const std::vector<Vec3> posePoints = targetPointsInFixed(fixed, 5);
  const double baseline = noInformationValue(o.metric);
  Mat4 current = o.initialMovingFromFixed;
  Mat4 searchCentre = current;
  std::vector<SearchPose> optima;  // the coarsest level's local optima, best first
  auto maskAt = [](const std::vector<Volume>& pyramid, int l) { return pyramid.empty() ? nullptr : &pyramid[size_t(l)]; };

  std::optional<LevelMetric> finestMetric;  // kept for the checks at the result
  for (int l = levelCount - 1; l >= 0; --l) {
    const auto levelStart = std::chrono::steady_clock::now();
    AF_ASSIGN(LevelMetric metric, LevelMetric::create(metricContext, fixedPyramid[size_t(l)], movingPyramid[size_t(l)], spec, setup,
                                                      maskAt(fixedMaskPyramid, l), maskAt(movingMaskPyramid, l)));
    double bestValue = -1e300, bestOverlap = 0.0;
    int levelEvaluations = 0;
    const int evaluationsBefore = result.evaluations;
    // One evaluation with progress and cancellation: the cost (or kNoOverlapCost) of a pose.
    auto costOf = [&](const Mat4& m) -> Result<double> {
      AF_ASSIGN(const Result<MetricValue> v, metric.evaluate(m));  // device errors abort
      ++levelEvaluations;
      if (v.ok() && v->value > bestValue) {
        bestValue = v->value;
        bestOverlap = v->overlapFraction;
      }
      if (progress) {
        RegistrationProgress pr{l, levelCount, evaluationsBefore + levelEvaluations, bestValue, false, m};
        if (!progress(pr)) return makeError(ErrorCode::Cancelled, "registration cancelled by the caller");
      }
      return v.ok() ? -v->value : kNoOverlapCost;
    };
    CostFunction cost = [&](const std::vector<double>& x) -> Result<double> {
      RigidParameters p;
      std::copy(x.begin(), x.end(), p.begin());
      return costOf(param.movingFromFixed(p));
    };

    const double spacing = smallestSpacing(fixedPyramid[size_t(l)]);
    const double scale = spacing / finestSpacing;
    PowellOptions po;
    po.maxIterations = o.maxIterationsPerLevel;
    po.maxEvaluations = o.maxEvaluationsPerLevel;
    po.initialStep = 2.0 * spacing;
    po.lineTolerance = o.toleranceMm * scale;
    po.parameterTolerance = 2.0 * o.toleranceMm * scale;
    po.relativeTolerance = o.relativeTolerance;
    po.maxStep = std::max(60.0, 30.0 * spacing);

    std::vector<Mat4> starts{current};
    if (l == levelCount - 1) {
      // Starting point: the given transform, or that transform moved so the centres of mass meet.
      AF_ASSIGN(Result<MetricValue> atInitial, metric.evaluate(current));
      result.evaluations++;
      result.preAlignmentUsed = "initial";
      std::optional<Mat4> other;  // the start not taken, also searched around
      if (o.preAlignment != PreAlignment::None) {
        const Vec3 comFixed = intensityCentreOfMass(fixedPyramid[size_t(l)]);
        const Vec3 comMoving = intensityCentreOfMass(movingPyramid[size_t(l)]);
        const Mat4 atCom = glm::translate(Mat4(1.0), comMoving - transformPoint(current, comFixed)) * current;
        AF_ASSIGN(Result<MetricValue> comValue, metric.evaluate(atCom));
        result.evaluations++;
        const bool useCom = o.preAlignment == PreAlignment::CentreOfMass
                                ? comValue.ok()
                                : comValue.ok() && (!atInitial.ok() || comValue->value > atInitial->value);
        if (useCom) {
          if (atInitial.ok()) other = current;
          current = atCom;
          atInitial = comValue;
          result.preAlignmentUsed = "centre_of_mass";
        } else if (comValue.ok()) {
          other = atCom;
        }
      }
      if (!atInitial.ok())
        return makeError(ErrorCode::InvalidArgument,
                         "the fields of view do not overlap at the start (" + atInitial.error().message +
                             "); give a rough alignment with --init" +
                             (o.preAlignment == PreAlignment::None ? " or allow --prealign auto" : ""));
      result.startMovingFromFixed = current;
      searchCentre = current;
      starts = {current};
      if (o.globalSearch) {
        // Score the grid around the start (and around the other start), then optimise from the
        // best distinct poses; the start itself is always one of them.
        std::vector<SearchPose> scored;
        std::vector<Mat4> centres{current};
        if (other && poseDistanceMm(*other, current, posePoints) > kDistinctMm) centres.push_back(*other);
        for (const Mat4& centre : centres)
          for (const Mat4& pose : searchGrid(centre, param, o.searchRotationDeg, o.searchTranslationMm)) {
            AF_ASSIGN(const double c, costOf(pose));
            scored.push_back({pose, -c, c < kNoOverlapCost});
          }
        result.searchPoses = int(scored.size());
        const double distinctMm = std::max(kDistinctMm, 2.0 * spacing);
        for (const SearchPose& p : bestDistinct(scored, o.localSearches, distinctMm, posePoints))
          if (poseDistanceMm(p.movingFromFixed, current, posePoints) > 1e-6) starts.push_back(p.movingFromFixed);
      }
    }

    // The local optimiser from each start (one, except on the coarsest level of a global search).
    PowellResult pr;
    Mat4 levelBest = current;
    std::vector<SearchPose> levelOptima;
    int sweeps = 0;
    for (size_t si = 0; si < starts.size(); ++si) {
      const Mat4& s = starts[si];
      param.base = s;
      // The start itself gets the level's full budget; the search's other poses a quarter: on
      // this coarse grid a genuine optimum is reached in well under that.
      PowellOptions runOptions = po;
      if (si > 0) runOptions.maxEvaluations = std::max(100, po.maxEvaluations / 4);
      AF_ASSIGN(PowellResult run, minimizePowell(cost, std::vector<double>(6, 0.0), runOptions));
      RigidParameters x;
      std::copy(run.x.begin(), run.x.end(), x.begin());
      const Mat4 pose = param.movingFromFixed(x);
      sweeps += run.iterations;
      levelOptima.push_back({pose, -run.cost, run.cost < kNoOverlapCost});
      if (levelOptima.size() == 1 || run.cost < pr.cost) {
        pr = run;
        levelBest = pose;
      }
    }
    param.base = levelBest;
    pr.x.assign(6, 0.0);
    if (l == levelCount - 1) optima = levelOptima;
    std::string polishReport;
    if (l == 0 && o.polish) {
      // Newton steps on the quadratic model until one moves less than the tolerance or a tenth of
      // the stencil, whichever is smaller (the first step usually removes most of the offset, the
      // second the model's own error; three at most).
      const double h = o.polishStepVoxels * spacing;
      for (int round = 0; round < kPolishRounds; ++round) {
        AF_ASSIGN(const QuadraticPolishResult q, polishQuadratic(cost, pr.x, h, kNoOverlapCost));
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s%s (step %.2g mm, stencil %.2g mm)", round ? "; " : "", q.reason.c_str(),
                      q.stepLength, h);
        polishReport += buf;
        if (!q.applied) break;
        pr.x = q.x;
        AF_ASSIGN(pr.cost, cost(pr.x));
        if (q.stepLength < std::min(o.toleranceMm, 0.1 * h)) break;  // converged
      }
    }
    RigidParameters best;
    std::copy(pr.x.begin(), pr.x.end(), best.begin());
    current = param.movingFromFixed(best);
    result.evaluations += levelEvaluations;

    LevelReport rep;
    rep.level = l;
    const MetricLevel& level = metric.forwardLevel();
    rep.fixedDims = level.fixed.dims();
    rep.movingDims = level.moving.dims();
    rep.fixedSpacingMm = spacing;
    rep.samples = level.sampleCount;
    rep.strideVoxels = level.lattice.strideVoxels;
    rep.evaluations = levelEvaluations;
    rep.iterations = starts.size() > 1 ? sweeps : pr.iterations;
    rep.value = -pr.cost;
    rep.overlapFraction = bestOverlap;
    rep.converged = pr.converged;
    rep.stopReason = pr.stopReason;
    rep.polish = polishReport;
    rep.backend = metric.backendName();
    if (rep.backend == "gpu") result.backend = "gpu";
    rep.seconds = seconds(levelStart);
    result.levels.push_back(rep);
    if (pr.cost >= kNoOverlapCost)
      return makeError(ErrorCode::NumericalFailure, "registration failed at pyramid level " + std::to_string(l) +
                                                        ": the volumes no longer overlap by " +
                                                        percent(o.minOverlapFraction));
    if (progress) {
      RegistrationProgress done{l, levelCount, result.evaluations, rep.value, true, current};
      if (!progress(done)) return makeError(ErrorCode::Cancelled, "registration cancelled by the caller");
    }
    if (l == 0) finestMetric = std::move(metric);
  }
  {
    // The finest level's metric at the result: refuse results that share no information.
    AF_ASSIGN(const JointHistogram h, finestMetric->forwardHistogram(current));
    const Entropies e = entropiesOf(h);
    const double share = (e.fixed + e.moving - e.joint) / std::max(1e-12, std::min(e.fixed, e.moving));
    result.sharedInformation = share;
    if (!(share >= kMinSharedInformation)) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "registration failed: at the result the volumes share almost no information (MI is %.1f%% of "
                    "the smaller entropy, need %.0f%%); do they show the same anatomy?",
                    100.0 * share, 100.0 * kMinSharedInformation);
      return makeError(ErrorCode::NotConverged, buf);
    }
  }
  const LevelReport& finest = result.levels.back();
  result.movingFromFixed = current;
  result.value = finest.value;
  result.overlapFraction = finest.overlapFraction;
  result.converged = finest.converged;

  // The evidence for the verdict (verdict.h).
  VerdictEvidence& ev = result.evidence;
  ev.converged = result.converged;
  ev.overlapFraction = result.overlapFraction;
  ev.sharedInformation = result.sharedInformation;
  ev.peakStepMm = o.peakStepMm > 0.0 ? o.peakStepMm : std::max(2.0, 2.0 * finestSpacing);
  {
    AF_ASSIGN(const Result<MetricValue> at, finestMetric->evaluate(current));
    const double v0 = at.ok() ? at->value : baseline;
    double drop = 1e300;
    param.base = current;
    for (int i = 0; i < 12; ++i) {
      RigidParameters p{};
      p[size_t(i / 2)] = (i % 2 ? -1.0 : 1.0) * ev.peakStepMm;
      AF_ASSIGN(const Result<MetricValue> v, finestMetric->evaluate(param.movingFromFixed(p)));
      const double vi = v.ok() ? v->value : baseline;
      drop = std::min(drop, (v0 - vi) / std::max(1e-12, v0 - baseline));
    }
    result.evaluations += 13;
    ev.peakDrop = drop;
  }
  ev.localSearches = int(optima.size());
  if (optima.size() > 1) {
    std::vector<SearchPose> sorted = bestDistinct(optima, int(optima.size()), 0.0, posePoints);
    const SearchPose& winner = sorted.front();
    for (size_t i = 1; i < sorted.size(); ++i) {
      const double d = poseDistanceMm(sorted[i].movingFromFixed, winner.movingFromFixed, posePoints);
      if (d < kDistinctMm) continue;
      ev.runnerUpGap = (winner.value - sorted[i].value) / std::max(1e-12, winner.value - baseline);
      ev.runnerUpDistanceMm = d;
      break;
    }
  }
  ev.beyondSearch = o.globalSearch && beyondSearchRegion(current, searchCentre, param.centerMm, o.searchRotationDeg,
                                                          o.searchTranslationMm);
  result.verdict = judgeRegistration(ev);
  result.seconds = seconds(start);
  return result;
}

}  // namespace af::registration

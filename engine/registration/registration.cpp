#include "registration/registration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <utility>

#include "registration/fast_cpu_metric.h"
#include "registration/gpu_metric.h"
#include "registration/powell.h"
#include "registration/pyramid.h"
#include "registration/quadratic_polish.h"
#include "registration/rigid_parameters.h"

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

Result<std::unique_ptr<MetricEvaluator>> makeEvaluator(const vk::Context* ctx, std::shared_ptr<const MetricLevel> level,
                                                       int cpuThreads) {
  if (!ctx) return std::unique_ptr<MetricEvaluator>(new FastCpuMetricEvaluator(std::move(level), cpuThreads));
  AF_ASSIGN(auto gpu, GpuMetricEvaluator::create(*ctx, std::move(level)));
  return std::unique_ptr<MetricEvaluator>(std::move(gpu));
}

// One pyramid level's metric: the forward evaluator (fixed lattice, moving resampled under T)
// and, for the symmetric metric, the inverse one (moving lattice, fixed resampled under T^-1,
// ranges swapped). Device errors come back as the outer error; a metric that cannot be computed
// at this transform (too little overlap) is the inner one.
class LevelMetric {
 public:
  static Result<LevelMetric> create(const vk::Context* ctx, const Volume& fixed, const Volume& moving,
                                    const HistogramSpec& spec, const RegistrationOptions& o) {
    LevelMetric m;
    m.kind_ = o.metric;
    m.minOverlap_ = o.minOverlapFraction;
    AF_ASSIGN(m.forwardLevel_, makeMetricLevel(fixed, moving, spec, o.maxSamplesPerLevel, o.samplingSeed));
    AF_ASSIGN(m.forward_, makeEvaluator(ctx, m.forwardLevel_, o.cpuThreads));
    if (o.symmetric) {
      HistogramSpec swapped = spec;
      std::swap(swapped.fixedRange, swapped.movingRange);
      AF_ASSIGN(auto inverseLevel, makeMetricLevel(moving, fixed, swapped, o.maxSamplesPerLevel, o.samplingSeed));
      AF_ASSIGN(m.inverse_, makeEvaluator(ctx, std::move(inverseLevel), o.cpuThreads));
    }
    return m;
  }

  Result<Result<MetricValue>> evaluate(const Mat4& movingFromFixed) {
    AF_ASSIGN(const JointHistogram h, forward_->histogram(movingFromFixed));
    Result<MetricValue> v = metricFromHistogram(h, kind_, minOverlap_);
    if (!inverse_ || !v.ok()) return v;
    AF_ASSIGN(const JointHistogram hi, inverse_->histogram(glm::inverse(movingFromFixed)));
    Result<MetricValue> vi = metricFromHistogram(hi, kind_, minOverlap_);
    if (!vi.ok()) return vi;
    MetricValue mean = *v;
    mean.value = 0.5 * (v->value + vi->value);
    mean.overlapFraction = std::min(v->overlapFraction, vi->overlapFraction);
    return Result<MetricValue>(mean);
  }

  // Forward evaluation only (what the result's shared-information check reads).
  Result<JointHistogram> forwardHistogram(const Mat4& movingFromFixed) { return forward_->histogram(movingFromFixed); }
  const MetricLevel& forwardLevel() const { return *forwardLevel_; }

 private:
  MetricKind kind_ = MetricKind::MutualInformation;
  double minOverlap_ = 0.1;
  std::shared_ptr<const MetricLevel> forwardLevel_;
  std::unique_ptr<MetricEvaluator> forward_, inverse_;
};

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
  if (o.bins < kMinBins || o.bins > kMaxBins)
    return makeError(ErrorCode::InvalidArgument, "--bins must be in [" + std::to_string(kMinBins) + ", " +
                                                     std::to_string(kMaxBins) + "], got " + std::to_string(o.bins));
  if (o.levels < 0 || o.levels > 8)
    return makeError(ErrorCode::InvalidArgument, "--levels must be in [0, 8] (0: automatic), got " + std::to_string(o.levels));
  if (o.maxSamplesPerLevel < 4096)
    return makeError(ErrorCode::InvalidArgument, "--samples must be at least 4096, got " + std::to_string(o.maxSamplesPerLevel));
  if (!(o.minOverlapFraction > 0.0 && o.minOverlapFraction <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "minimum overlap fraction must be in (0, 1]");
  if (!(o.toleranceMm > 0.0) || !(o.relativeTolerance > 0.0) || o.maxIterationsPerLevel < 1 ||
      o.maxEvaluationsPerLevel < 10)
    return makeError(ErrorCode::InvalidArgument, "optimizer tolerances and limits must be positive");
  if (!(o.polishStepVoxels > 0.0 && o.polishStepVoxels <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "the polish stencil must be in (0, 1] voxel");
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

Result<RegistrationResult> registerRigid(const Volume& fixed, const Volume& moving, const RegistrationOptions& o,
                                         const vk::Context* ctx, const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  AF_TRY(validateRegistrationOptions(o));
  AF_TRY(validateRegistrationInputs(fixed, moving));
  const int levelCount = o.levels > 0 ? o.levels : automaticLevelCount(fixed.dims(), moving.dims());
  AF_ASSIGN(std::vector<Volume> fixedPyramid, buildPyramid(fixed, levelCount));
  AF_ASSIGN(std::vector<Volume> movingPyramid, buildPyramid(moving, levelCount));

  HistogramSpec spec;
  spec.bins = o.bins;
  spec.fixedRange = fixed.valueRange();
  spec.movingRange = moving.valueRange();
  spec.minOverlapFraction = o.minOverlapFraction;

  RegistrationResult result;
  result.metric = o.metric;
  result.backend = ctx ? "gpu" : "cpu";
  RigidParametrization param;
  param.centerMm = fixed.centerWorld();
  {
    Vec3 lo, hi;
    fixed.worldBounds(lo, hi);
    param.radiusMm = std::max(1.0, 0.5 * (hi - lo).x + 0.5 * (hi - lo).y + 0.5 * (hi - lo).z) / 3.0;
  }
  const double finestSpacing = smallestSpacing(fixedPyramid[0]);
  Mat4 current = o.initialMovingFromFixed;

  std::optional<LevelMetric> finestMetric;  // kept for the check at the result
  for (int l = levelCount - 1; l >= 0; --l) {
    const auto levelStart = std::chrono::steady_clock::now();
    AF_ASSIGN(LevelMetric metric, LevelMetric::create(ctx, fixedPyramid[size_t(l)], movingPyramid[size_t(l)], spec, o));

    if (l == levelCount - 1) {
      // Starting point: the given transform, or that transform moved so the centres of mass meet.
      AF_ASSIGN(Result<MetricValue> atInitial, metric.evaluate(current));
      result.evaluations++;
      result.preAlignmentUsed = "initial";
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
          current = atCom;
          atInitial = comValue;
          result.preAlignmentUsed = "centre_of_mass";
        }
      }
      if (!atInitial.ok())
        return makeError(ErrorCode::InvalidArgument,
                         "the fields of view do not overlap at the start (" + atInitial.error().message +
                             "); give a rough alignment with --init" +
                             (o.preAlignment == PreAlignment::None ? " or allow --prealign auto" : ""));
      result.startMovingFromFixed = current;
    }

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
    param.base = current;

    double bestValue = -1e300, bestOverlap = 0.0;
    int levelEvaluations = 0;
    const int evaluationsBefore = result.evaluations;
    CostFunction cost = [&](const std::vector<double>& x) -> Result<double> {
      RigidParameters p;
      std::copy(x.begin(), x.end(), p.begin());
      const Mat4 m = param.movingFromFixed(p);
      AF_ASSIGN(const Result<MetricValue> v, metric.evaluate(m));  // device errors abort
      ++levelEvaluations;
      const double c = v.ok() ? -v->value : kNoOverlapCost;
      if (v.ok() && v->value > bestValue) {
        bestValue = v->value;
        bestOverlap = v->overlapFraction;
      }
      if (progress) {
        RegistrationProgress pr{l, levelCount, evaluationsBefore + levelEvaluations, bestValue, false, m};
        if (!progress(pr)) {
          return makeError(ErrorCode::Cancelled, "registration cancelled by the caller");
        }
      }
      return c;
    };
    AF_ASSIGN(PowellResult pr, minimizePowell(cost, std::vector<double>(6, 0.0), po));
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
    rep.samples = level.lattice.count();
    rep.strideVoxels = level.lattice.strideVoxels;
    rep.evaluations = levelEvaluations;
    rep.iterations = pr.iterations;
    rep.value = -pr.cost;
    rep.overlapFraction = bestOverlap;
    rep.converged = pr.converged;
    rep.stopReason = pr.stopReason;
    rep.polish = polishReport;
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
  result.seconds = seconds(start);
  return result;
}

}  // namespace af::registration

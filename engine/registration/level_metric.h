// One pyramid level's metric as the optimiser sees it (registration.cpp, global_search.cpp,
// verdict.cpp): the forward evaluator (fixed lattice, moving resampled under T) and, for the
// symmetric metric, the inverse one (moving lattice, fixed resampled under T^-1, ranges
// swapped). Each direction samples only inside its own grid's mask when one is given
// (foreground_mask.h), and scores over all its samples (metricOverAllSamples) unless the
// plain inside-only estimate is asked for. Device errors come back as the outer error; a metric
// that cannot be computed at this transform (too little overlap) is the inner one.
#pragma once

#include <memory>

#include "registration/metric_evaluator.h"
#include "registration/registration.h"

namespace af::registration {

struct LevelMetricSetup {
  MetricKind kind = MetricKind::MutualInformation;
  double minOverlapFraction = 0.1;
  int64_t maxSamples = 1 << 18;
  uint32_t samplingSeed = 1;
  bool symmetric = false;
  bool allSamples = true;
  int cpuThreads = 0;
};

class LevelMetric {
 public:
  // fixedMask / movingMask: optional, on this level's grids.
  static Result<LevelMetric> create(const vk::Context* ctx, const Volume& fixed, const Volume& moving,
                                    const HistogramSpec& spec, const LevelMetricSetup& setup,
                                    const Volume* fixedMask = nullptr, const Volume* movingMask = nullptr);

  Result<Result<MetricValue>> evaluate(const Mat4& movingFromFixed);

  // Forward evaluation only (what the result's shared-information check reads).
  Result<JointHistogram> forwardHistogram(const Mat4& movingFromFixed) { return forward_->histogram(movingFromFixed); }
  const MetricLevel& forwardLevel() const { return forward_->level(); }
  std::string backendName() const { return forward_->backendName(); }  // "gpu", or "cpu-fast" for small levels

 private:
  Result<MetricValue> score(const JointHistogram& h, const MetricLevel& level) const;
  LevelMetricSetup setup_;
  std::unique_ptr<MetricEvaluator> forward_, inverse_;
};

}  // namespace af::registration

// CPU reference of the joint histogram in double precision: the same lattice voxels, fixed
// bins and moving binning rule as the kernel, with the moving volume sampled by
// core/sampling.h's sampleTrilinear (what a linear clamp-to-edge sampler computes) at positions
// transformed in double. Rows are split over threads; each thread fills its own integer
// histogram and they are summed, so the result does not depend on the thread count.
#pragma once

#include "registration/metric_evaluator.h"

namespace af::registration {

class CpuMetricEvaluator final : public MetricEvaluator {
 public:
  // threads <= 0: std::thread::hardware_concurrency().
  explicit CpuMetricEvaluator(std::shared_ptr<const MetricLevel> level, int threads = 0);
  Result<JointHistogram> histogram(const Mat4& movingFromFixed) override;
  const MetricLevel& level() const override { return *level_; }
  std::string backendName() const override { return "cpu"; }

 private:
  std::shared_ptr<const MetricLevel> level_;
  int threads_ = 1;
};

}  // namespace af::registration

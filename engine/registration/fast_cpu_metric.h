// A fast CPU path for the joint histogram: the reference's lattice and binning rule, but the
// moving volume read as stored (1, 2 or 4 bytes a voxel) with inline float trilinear
// interpolation and the rescale folded into the binning, all cores. It is the fallback when no
// Vulkan device is present, the default on a CPU device, and the "plain C++" yardstick for the
// compute path's speed (LAVAPIPE.md: 60 ms for a 256^3 evaluation on 2 threads).
// Its histogram matches the double reference to within rounding (same argument as the GPU's).
#pragma once

#include <array>
#include <vector>

#include "registration/metric_evaluator.h"

namespace af::registration {

class FastCpuMetricEvaluator final : public MetricEvaluator {
 public:
  explicit FastCpuMetricEvaluator(std::shared_ptr<const MetricLevel> level, int threads = 0);
  Result<JointHistogram> histogram(const Mat4& movingFromFixed) override;
  const MetricLevel& level() const override { return *level_; }
  std::string backendName() const override { return "cpu-fast"; }

 private:
  std::shared_ptr<const MetricLevel> level_;
  // Every sampled point's fixed-voxel position (SampleLattice::fixedPoint, in float) and fixed
  // bin, computed once per level (the hashes and clamps in double cost more than the resampling
  // itself); on a masked level only MetricLevel::sampledPoints.
  std::vector<std::array<float, 3>> points_;
  std::vector<uint8_t> bins_;
  std::vector<std::vector<uint64_t>> partial_;  // per-thread histograms, reused by every evaluation
  int threads_ = 1;
};

}  // namespace af::registration

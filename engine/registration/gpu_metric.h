// The compute-shader joint histogram (shaders/registration/joint_histogram.comp): the level's
// moving volume is uploaded once as a 3-D texture (R16_UNORM / R32_SFLOAT, linear filtering,
// clamp to edge), the fixed bins once as a packed byte buffer (and a masked level's list of
// sampled points); an evaluation pushes the
// transform, clears the histogram, dispatches, waits on a fence and reads 4 * bins^2 bytes.
#pragma once

#include "registration/metric_evaluator.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/image.h"
#include "vk/kernel.h"
#include "vk/volume_texture.h"

namespace af::vk {
class Context;
}

namespace af::registration {

struct GpuEvaluationTiming {
  double gpuMs = 0.0;    // timestamps around the dispatch
  double totalMs = 0.0;  // CPU wall time of the whole evaluation
};

// Largest bin count whose packed joint histogram fits the device's shared memory (64 for 32 KiB).
int maxGpuHistogramBins(const vk::Context& ctx);

// How the joint-histogram kernel splits `samples` lattice samples among workgroups for a
// histogram of `cells` cells, on a device that ends an invocation's loops after `loopLimit`
// iterations in all (0: no limit; vk::Context::shaderLoopLimit): a few dozen groups, more where
// a group's share would take an invocation past half the limit.
struct HistogramGroupSizing {
  uint32_t groups = 1, samplesPerGroup = 1;
};
HistogramGroupSizing histogramGroupSizing(int64_t samples, size_t cells, int loopLimit);
// The loop iterations an invocation of joint_histogram.comp makes for a group's share.
int64_t histogramLoopIterations(int64_t samplesPerGroup, size_t cells);

class GpuMetricEvaluator final : public MetricEvaluator {
 public:
  // Uploads the level; DeviceUnavailable/DeviceLost when the device cannot take it.
  static Result<std::unique_ptr<GpuMetricEvaluator>> create(const vk::Context& ctx,
                                                            std::shared_ptr<const MetricLevel> level);
  Result<JointHistogram> histogram(const Mat4& movingFromFixed) override;
  const MetricLevel& level() const override { return *level_; }
  std::string backendName() const override { return "gpu"; }
  const GpuEvaluationTiming& lastTiming() const { return timing_; }
  // Workgroups per dispatch and lattice samples per workgroup (for benchmarks and tests).
  uint32_t groups() const { return groups_; }
  uint32_t samplesPerGroup() const { return samplesPerGroup_; }

 private:
  GpuMetricEvaluator() = default;
  void unpackSlabs(const uint32_t* words, JointHistogram& h) const;
  const vk::Context* ctx_ = nullptr;
  std::shared_ptr<const MetricLevel> level_;
  vk::VolumeTexture texture_;
  vk::Sampler sampler_;
  vk::Kernel kernel_;
  vk::Buffer fixedBins_;
  vk::Buffer sampledPoints_;  // MetricLevel::sampledPoints on a masked level, else one unused word
  vk::Buffer histogram_;
  vk::TimestampQueries queries_;
  uint32_t groups_ = 1, samplesPerGroup_ = 1, slabWords_ = 0, totalSamples_ = 0;
  GpuEvaluationTiming timing_;
};

}  // namespace af::registration

#include "registration/level_metric.h"

#include <algorithm>
#include <utility>

#include "registration/fast_cpu_metric.h"
#include "registration/gpu_metric.h"

namespace af::registration {

namespace {
// Levels with fewer samples than this run on the fast CPU path even when a device is given:
// there the fixed cost of a dispatch (record, submit, fence wait, read back 48 slabs), about
// 3 ms per evaluation on lavapipe, outweighs the work (measured on the coarse level of the
// vessel-only benchmark pair: 1247 evaluations of 25,777 samples took 4.5 s on the device).
constexpr int64_t kMinSamplesForDevice = 65536;

Result<std::unique_ptr<MetricEvaluator>> makeEvaluator(const vk::Context* ctx, std::shared_ptr<const MetricLevel> level,
                                                       int cpuThreads) {
  if (!ctx || level->sampleCount < kMinSamplesForDevice) return std::unique_ptr<MetricEvaluator>(new FastCpuMetricEvaluator(std::move(level), cpuThreads));
  AF_ASSIGN(auto gpu, GpuMetricEvaluator::create(*ctx, std::move(level)));
  return std::unique_ptr<MetricEvaluator>(std::move(gpu));
}
}  // namespace

Result<LevelMetric> LevelMetric::create(const vk::Context* ctx, const Volume& fixed, const Volume& moving,
                                        const HistogramSpec& spec, const LevelMetricSetup& setup,
                                        const Volume* fixedMask, const Volume* movingMask) {
  LevelMetric m;
  m.setup_ = setup;
  AF_ASSIGN(auto forwardLevel, makeMetricLevel(fixed, moving, spec, setup.maxSamples, setup.samplingSeed, fixedMask));
  AF_ASSIGN(m.forward_, makeEvaluator(ctx, std::move(forwardLevel), setup.cpuThreads));
  if (setup.symmetric) {
    HistogramSpec swapped = spec;
    std::swap(swapped.fixedRange, swapped.movingRange);
    AF_ASSIGN(auto inverseLevel, makeMetricLevel(moving, fixed, swapped, setup.maxSamples, setup.samplingSeed, movingMask));
    AF_ASSIGN(m.inverse_, makeEvaluator(ctx, std::move(inverseLevel), setup.cpuThreads));
  }
  return m;
}

Result<MetricValue> LevelMetric::score(const JointHistogram& h, const MetricLevel& level) const {
  if (setup_.allSamples) return metricOverAllSamples(h, level.fixedBinTotals, setup_.kind, setup_.minOverlapFraction);
  return metricFromHistogram(h, setup_.kind, setup_.minOverlapFraction);
}

Result<Result<MetricValue>> LevelMetric::evaluate(const Mat4& movingFromFixed) {
  AF_ASSIGN(const JointHistogram h, forward_->histogram(movingFromFixed));
  Result<MetricValue> v = score(h, forward_->level());
  if (!inverse_ || !v.ok()) return v;
  AF_ASSIGN(const JointHistogram hi, inverse_->histogram(glm::inverse(movingFromFixed)));
  Result<MetricValue> vi = score(hi, inverse_->level());
  if (!vi.ok()) return vi;
  MetricValue mean = *v;
  mean.value = 0.5 * (v->value + vi->value);
  mean.overlapFraction = std::min(v->overlapFraction, vi->overlapFraction);
  return Result<MetricValue>(mean);
}

}  // namespace af::registration

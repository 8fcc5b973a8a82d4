#include "registration/gpu_metric.h"

#include <chrono>
#include <algorithm>
#include <cstring>
#include <vector>

#include "registration/joint_histogram.comp.h"
#include "shared/registration.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::registration {

static_assert(sizeof(gpu::RegistrationHistogramPush) == 112, "push constant layout must match std430");

namespace {
// Workgroups per dispatch: each takes a contiguous share of the lattice (at least
// kMinSamplesPerGroup samples) and owns one output slab (3 * bins^2 + 4 uints) that the host
// sums. A few dozen groups balance lavapipe's threads; more would only add slabs to sum.
constexpr int64_t kMaxGroups = 48;
constexpr int64_t kMinSamplesPerGroup = 8192;

gpu::vec4 row(const Mat4& m, int r) { return {float(m[0][r]), float(m[1][r]), float(m[2][r]), float(m[3][r])}; }
}  // namespace

int64_t histogramLoopIterations(int64_t samplesPerGroup, size_t cells) {
  // joint_histogram.comp: the clearing loop over the cells, then per flush of kFlush samples
  // RUNS_PER_FLUSH batches of SAMPLES_PER_INVOCATION samples (each batch a loop pass and its
  // samples' passes) and a loop over the cells; + 1 per loop for its exit test.
  const int64_t cellPasses = int64_t((cells + AF_REGISTRATION_GROUP_SIZE - 1) / AF_REGISTRATION_GROUP_SIZE) + 1;
  const int64_t flushes = (samplesPerGroup + AF_REGISTRATION_FLUSH_SAMPLES - 1) / AF_REGISTRATION_FLUSH_SAMPLES;
  const int64_t perFlush = AF_REGISTRATION_RUNS_PER_FLUSH * (AF_REGISTRATION_SAMPLES_PER_INVOCATION + 2) + 1 + cellPasses;
  return cellPasses + flushes * perFlush + 1;
}

HistogramGroupSizing histogramGroupSizing(int64_t samples, size_t cells, int loopLimit) {
  int64_t groups = std::clamp<int64_t>(samples / kMinSamplesPerGroup, 1, kMaxGroups);
  if (loopLimit > 0) {
    // Whole flushes per group while an invocation stays under half the limit (llvmpipe: a
    // longer share would end the loops early and drop samples without an error).
    int64_t flushes = 1;
    while (histogramLoopIterations((flushes + 1) * AF_REGISTRATION_FLUSH_SAMPLES, cells) <= loopLimit / 2) ++flushes;
    const int64_t maxPerGroup = flushes * AF_REGISTRATION_FLUSH_SAMPLES;
    groups = std::max(groups, (samples + maxPerGroup - 1) / maxPerGroup);
  }
  HistogramGroupSizing s;
  s.samplesPerGroup = uint32_t((samples + groups - 1) / groups);
  s.groups = uint32_t((samples + s.samplesPerGroup - 1) / s.samplesPerGroup);
  return s;
}

int maxGpuHistogramBins(const vk::Context& ctx) {
  // Two uint32 arrays of bins^2 cells must fit the device's shared memory.
  int bins = 2;
  while (uint64_t(bins + 1) * uint64_t(bins + 1) * 8 <= ctx.limits().maxComputeSharedMemorySize) ++bins;
  return std::min(bins, kMaxBins);
}

Result<std::unique_ptr<GpuMetricEvaluator>> GpuMetricEvaluator::create(const vk::Context& ctx,
                                                                       std::shared_ptr<const MetricLevel> level) {
  std::unique_ptr<GpuMetricEvaluator> e(new GpuMetricEvaluator());
  e->ctx_ = &ctx;
  e->level_ = std::move(level);
  const MetricLevel& L = *e->level_;
  const int bins = L.spec.bins;
  if (bins > maxGpuHistogramBins(ctx))
    return makeError(ErrorCode::Unsupported, std::to_string(bins) + " histogram bins do not fit the shared memory of " +
                                                 ctx.deviceName() + " (at most " +
                                                 std::to_string(maxGpuHistogramBins(ctx)) + ")");
  if (L.spec.weightOne > kMaxWeightOne || L.lattice.count() >= (int64_t(1) << 32))
    return makeError(ErrorCode::InvalidArgument, "too many samples for the joint-histogram kernel");
  AF_ASSIGN(e->texture_, vk::uploadVolume(ctx, L.moving));
  const size_t cells = size_t(bins) * size_t(bins);
  // A masked level walks only its listed points (MetricLevel::sampledPoints).
  const bool compacted = L.masked;
  const int64_t count = compacted ? int64_t(L.sampledPoints.size()) : L.lattice.count();
  const HistogramGroupSizing sizing = histogramGroupSizing(count, cells, ctx.shaderLoopLimit());
  e->samplesPerGroup_ = sizing.samplesPerGroup;
  e->groups_ = sizing.groups;
  e->slabWords_ = uint32_t(AF_REGISTRATION_SLAB_HEADER_WORDS + AF_REGISTRATION_SLAB_CELL_WORDS * cells);
  try {
    e->kernel_ = vk::Kernel(
        ctx, vk::describeKernel("joint_histogram", k_joint_histogram_comp_spv,
                                {vk::BindingType::CombinedImageSampler, vk::BindingType::StorageBuffer,
                                 vk::BindingType::StorageBuffer, vk::BindingType::StorageBuffer},
                                sizeof(gpu::RegistrationHistogramPush), {uint32_t(bins), compacted ? 1u : 0u}));
    e->sampler_ = vk::Sampler::clampToEdge(ctx, VK_FILTER_LINEAR);
    // Bytes packed little-endian into uints, padded to a whole word.
    const size_t binBytes = (L.fixedBins.size() + 3) / 4 * 4;
    e->fixedBins_ = vk::Buffer(ctx, binBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload);
    std::memset(e->fixedBins_.mapped(), 0, binBytes);
    std::memcpy(e->fixedBins_.mapped(), L.fixedBins.data(), L.fixedBins.size());
    e->fixedBins_.flush();
    const size_t pointBytes = std::max<size_t>(4, L.sampledPoints.size() * 4);
    e->sampledPoints_ = vk::Buffer(ctx, pointBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload);
    std::memset(e->sampledPoints_.mapped(), 0, pointBytes);
    if (compacted) std::memcpy(e->sampledPoints_.mapped(), L.sampledPoints.data(), L.sampledPoints.size() * 4);
    e->sampledPoints_.flush();
    e->totalSamples_ = uint32_t(count);
    e->histogram_ = vk::Buffer(ctx, size_t(e->groups_) * e->slabWords_ * 4,
                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                               vk::MemoryUse::Readback);
    e->queries_ = vk::TimestampQueries(ctx, 2);
  } catch (const vk::VulkanError& err) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the joint-histogram kernel failed: ") + err.what());
  }
  return e;
}

void GpuMetricEvaluator::unpackSlabs(const uint32_t* words, JointHistogram& h) const {
  // Sum the workgroups' (count, 64-bit upper-weight sum) cells, then split each into its two bins.
  const size_t n = size_t(h.bins), cells = n * n;
  std::vector<uint64_t> count(cells, 0), upper(cells, 0);
  h.outside = 0;
  for (uint32_t g = 0; g < groups_; ++g) {
    const uint32_t* slab = words + size_t(g) * slabWords_;
    h.outside += slab[0];
    const uint32_t* cell = slab + AF_REGISTRATION_SLAB_HEADER_WORDS;
    for (size_t c = 0; c < cells; ++c, cell += AF_REGISTRATION_SLAB_CELL_WORDS) {
      count[c] += cell[0];
      upper[c] += uint64_t(cell[1]) | (uint64_t(cell[2]) << 32);
    }
  }
  h.counts.assign(cells, 0);
  for (size_t f = 0; f < n; ++f)
    for (size_t m = 0; m < n; ++m) {
      const size_t c = f * n + m;
      h.counts[c] += count[c] * h.weightOne - upper[c];
      if (m + 1 < n) h.counts[c + 1] += upper[c];
    }
}

Result<JointHistogram> GpuMetricEvaluator::histogram(const Mat4& movingFromFixed) {
  const auto start = std::chrono::steady_clock::now();
  if (!allFinite(movingFromFixed))
    return makeError(ErrorCode::NumericalFailure, "transform holds NaN or inf");
  const MetricLevel& L = *level_;
  const SampleLattice& lat = L.lattice;
  const int bins = L.spec.bins;
  const Mat4 tc = movingTextureFromFixedVoxel(L, movingFromFixed);
  gpu::RegistrationHistogramPush push{};
  push.textureFromFixedVoxelRow0 = row(tc, 0);
  push.textureFromFixedVoxelRow1 = row(tc, 1);
  push.textureFromFixedVoxelRow2 = row(tc, 2);
  push.latticeX = int(lat.dims.x);
  push.latticeY = int(lat.dims.y);
  push.latticeZ = int(lat.dims.z);
  push.strideVoxels = lat.strideVoxels;
  push.fixedMaxX = int(lat.fixedDims.x - 1);
  push.fixedMaxY = int(lat.fixedDims.y - 1);
  push.fixedMaxZ = int(lat.fixedDims.z - 1);
  push.jitterSeed = lat.jitterSeed;
  // t = (sample * valueScale + valueOffset - min) * (bins - 1) / (max - min)
  const double k = double(bins - 1) / (L.spec.movingRange.max - L.spec.movingRange.min);
  push.binScale = float(texture_.valueScale * k);
  push.binOffset = float((texture_.valueOffset - L.spec.movingRange.min) * k);
  push.samplesPerGroup = samplesPerGroup_;
  push.totalSamples = totalSamples_;
  push.weightOne = L.spec.weightOne;
  push.slabWords = slabWords_;

  JointHistogram h;
  h.bins = bins;
  h.weightOne = L.spec.weightOne;
  h.samples = L.sampleCount;
  try {
    vk::OneShot once(*ctx_);
    queries_.resetQueries(once.cmd());
    vkCmdFillBuffer(once.cmd(), histogram_.handle(), 0, VK_WHOLE_SIZE, 0);
    vk::memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    queries_.write(once.cmd(), 0, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
    kernel_.dispatch(once.cmd(),
                     {vk::DescriptorRef::sampledImage(texture_.image.view(), sampler_.handle()),
                      vk::DescriptorRef::storageBuffer(fixedBins_), vk::DescriptorRef::storageBuffer(histogram_),
                      vk::DescriptorRef::storageBuffer(sampledPoints_)},
                     &push, groups_);
    queries_.write(once.cmd(), 1, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    vk::memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    once.submitAndWait();
    histogram_.invalidate();
    unpackSlabs(histogram_.as<uint32_t>(), h);
    timing_.gpuMs = queries_.millisecondsBetween(0, 1);
  } catch (const vk::VulkanError& err) {
    return makeError(ErrorCode::DeviceLost, std::string("joint-histogram evaluation failed: ") + err.what());
  }
  timing_.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return h;
}

}  // namespace af::registration

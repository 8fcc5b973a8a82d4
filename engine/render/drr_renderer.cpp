#include "render/drr_renderer.h"

#include "render/drr.comp.h"
#include "render/loop_limit.h"
#include "shared/drr.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::render {

static_assert(sizeof(gpu::DrrPush) == 128, "DRR push constants must fit the portable 128 bytes");

namespace {
gpu::vec4 toGpu(const Vec3& v, double w = 0.0) { return {float(v.x), float(v.y), float(v.z), float(w)}; }
}  // namespace

Result<DrrRenderer> DrrRenderer::create(const vk::Context& ctx) {
  DrrRenderer r;
  r.ctx_ = &ctx;
  try {
    r.kernel_ = vk::Kernel(ctx, vk::describeKernel("drr", k_drr_comp_spv,
                                                   {vk::BindingType::CombinedImageSampler, vk::BindingType::StorageBuffer},
                                                   sizeof(gpu::DrrPush)));
    r.sampler_ = vk::Sampler::clampToEdge(ctx, VK_FILTER_LINEAR);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the DRR pipeline failed: ") + e.what());
  }
  return r;
}

Result<Image> DrrRenderer::lineIntegrals(const vk::VolumeTexture& tex, const Mat4& voxelFromWorld,
                                         const PerspectiveProjection& p, const AttenuationMap& att,
                                         KernelTiming* timing) const {
  AF_TRY(validatePerspectiveProjection(p));
  // A ray's chord through the grid is at most its longest diagonal; drr.comp takes
  // ceil(chord / step) samples in one loop.
  if (ctx_->shaderLoopLimit() > 0)
    AF_TRY(checkRayLoopLimit(*ctx_, "DRR", gridDiagonalMm(tex.dims, Mat3(glm::inverse(voxelFromWorld))), p.stepMm));
  // mu = muPerValue * (sample * valueScale + valueOffset) + muOffset, folded into one affine map.
  const double muScale = att.muPerValue * tex.valueScale;
  const double muOffset = att.muPerValue * tex.valueOffset + att.muOffset;
  gpu::DrrPush push{};
  push.sourceVoxel = toGpu(transformPoint(voxelFromWorld, p.sourceMm), p.stepMm);
  push.pixelVoxel = toGpu(transformPoint(voxelFromWorld, p.pixelOriginMm), muScale);
  push.duVoxel = toGpu(transformVector(voxelFromWorld, p.duMm), muOffset);
  push.dvVoxel = toGpu(transformVector(voxelFromWorld, p.dvMm));
  push.rayMm = toGpu(p.pixelOriginMm - p.sourceMm);
  push.duMm = toGpu(p.duMm);
  push.dvMm = toGpu(p.dvMm);
  push.size = {p.width, p.height};
  return runVolumeImageKernel(*ctx_, kernel_, tex, sampler_, &push, p.width, p.height, timing);
}

}  // namespace af::render

#include "render/drr_renderer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "render/drr.comp.h"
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
  if (const int limit = ctx_->shaderLoopLimit(); limit > 0) {
    // A ray's chord through the grid is at most its longest diagonal; drr.comp takes
    // ceil(chord / step) samples in one loop.
    const Mat3 worldFromVoxel3(glm::inverse(voxelFromWorld));
    double diagonalMm = 0.0;
    for (double sy : {-1.0, 1.0})
      for (double sz : {-1.0, 1.0})
        diagonalMm = std::max(diagonalMm, glm::length(worldFromVoxel3 * Vec3(tex.dims.x, sy * tex.dims.y, sz * tex.dims.z)));
    const double samples = std::ceil(diagonalMm / p.stepMm);
    if (samples >= limit) {
      std::ostringstream msg;
      msg << "DRR: at a step of " << p.stepMm << " mm a ray across this volume (" << std::lround(diagonalMm)
          << " mm corner to corner) takes up to " << std::llround(samples) << " samples, and this device ends a shader's loops after "
          << limit << " iterations (lavapipe): use a step of at least " << std::ceil(1e4 * diagonalMm / (limit - 1)) / 1e4 << " mm";
      return makeError(ErrorCode::InvalidArgument, msg.str());
    }
  }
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

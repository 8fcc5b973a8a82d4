#include "render/projection_renderer.h"

#include <algorithm>
#include <cmath>

#include "render/loop_limit.h"
#include "render/project.comp.h"
#include "shared/projection.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::render {

static_assert(sizeof(gpu::ProjectionPush) == 96, "push constant layout must match std430");

namespace {
gpu::vec4 toGpu(const Vec3& v) { return {float(v.x), float(v.y), float(v.z), 0.0f}; }
}  // namespace

Result<ProjectionRenderer> ProjectionRenderer::create(const vk::Context& ctx) {
  ProjectionRenderer r;
  r.ctx_ = &ctx;
  try {
    for (int mode = 0; mode < 3; ++mode) {
      r.kernels_[size_t(mode)] = vk::Kernel(
          ctx, vk::describeKernel("project", k_project_comp_spv,
                                  {vk::BindingType::CombinedImageSampler, vk::BindingType::StorageBuffer},
                                  sizeof(gpu::ProjectionPush), {uint32_t(mode)}));
    }
    r.sampler_ = vk::Sampler::clampToEdge(ctx, VK_FILTER_LINEAR);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the projection pipelines failed: ") + e.what());
  }
  return r;
}

Result<Image> ProjectionRenderer::render(const vk::VolumeTexture& tex, const ParallelProjection& p,
                                         ProjectionMode mode, ProjectionTiming* timing) const {
  gpu::ProjectionPush push{};
  const Mat4& m = tex.textureFromWorld;
  push.origin = toGpu(transformPoint(m, p.originMm));
  push.du = toGpu(transformVector(m, p.duMm));
  push.dv = toGpu(transformVector(m, p.dvMm));
  push.step = toGpu(transformVector(m, p.stepMm));
  push.size = {p.width, p.height};
  push.valueScale = float(tex.valueScale);
  push.valueOffset = float(tex.valueOffset);
  push.missValue = float(p.missValue);
  const Vec3 s = transformVector(m, p.stepMm);
  const double len = glm::length(s);
  if (ctx_->shaderLoopLimit() > 0 && len > 0.0) {
    // project.comp samples the unit texture box at multiples of the step s: a chord along the
    // direction d = s / |s| is at most 1 / |d_i| on every axis i (texture units), chord / |s|
    // steps of |stepMm| each.
    double chord = std::sqrt(3.0);
    for (int i = 0; i < 3; ++i)
      if (std::abs(s[i]) > 0.0) chord = std::min(chord, len / std::abs(s[i]));
    const double stepMm = glm::length(p.stepMm);
    AF_TRY(checkRayLoopLimit(*ctx_, "projection", chord / len * stepMm, stepMm));
  }

  return runVolumeImageKernel(*ctx_, kernels_[size_t(mode)], tex, sampler_, &push, p.width, p.height, timing);
}

}  // namespace af::render

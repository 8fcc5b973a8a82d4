// ProjectionRenderer: MIP / MinIP / mean projections of a volume texture on the GPU, along any
// direction (core/parallel_projection.h defines the geometry and the CPU reference).
#pragma once

#include <array>

#include "core/image.h"
#include "core/parallel_projection.h"
#include "render/image_kernel.h"
#include "vk/image.h"
#include "vk/kernel.h"
#include "vk/volume_texture.h"

namespace af::render {

using ProjectionTiming = KernelTiming;

class ProjectionRenderer {
 public:
  // Builds the three pipeline variants at start-up (pipeline creation is a JIT on lavapipe).
  static Result<ProjectionRenderer> create(const vk::Context& ctx);

  Result<Image> render(const vk::VolumeTexture& texture, const ParallelProjection& projection,
                       ProjectionMode mode, ProjectionTiming* timing = nullptr) const;

 private:
  const vk::Context* ctx_ = nullptr;
  std::array<vk::Kernel, 3> kernels_;  // indexed by ProjectionMode
  vk::Sampler sampler_;
};

}  // namespace af::render

// EmptySpaceGrid: the one empty-space structure of the volume renderers (shaders/volume/
// empty_space.glsl). Per brick of AF_BRICK_SIZE^3 voxels it holds the physical min and max over
// the brick and a margin (built on the GPU when the volume changes) and whether the transfer
// function makes any of that range visible (rebuilt on the GPU when the function changes).
// Ray casters skip invisible bricks, and for MIP/MinIP bricks that cannot beat the ray's
// current result; both are exact for the samples they keep.
#pragma once

#include <vector>

#include "core/result.h"
#include "core/volume.h"
#include "shared/volume_render.h"
#include "vk/buffer.h"
#include "vk/kernel.h"
#include "vk/volume_texture.h"

namespace af::render {

struct BrickRecord {  // the GLSL struct Brick
  float minValue = 0.0f, maxValue = 0.0f, visible = 1.0f, pad = 0.0f;
};

Dims3 brickCountFor(const Dims3& volumeDims);

// The ranges in double on the CPU, for tests: same bricks, same margin, physical values.
std::vector<BrickRecord> referenceBrickRanges(const Volume& volume);

class EmptySpaceGrid {
 public:
  static Result<EmptySpaceGrid> create(const vk::Context& ctx);

  // (Re)allocates for the texture's grid (call between frames) and records the range kernel;
  // a barrier makes the ranges visible to later compute and host reads.
  void recordBuild(VkCommandBuffer cmd, const vk::VolumeTexture& texture);
  // The visibility kernel for a transfer function's prefix table (visibilityPrefix), copied
  // into the grid's own buffer by setVisibilityPrefix (between frames).
  void setVisibilityPrefix(const std::vector<uint32_t>& prefix);
  void recordClassify(VkCommandBuffer cmd, double tfValueMin, double tfValueMax);

  const vk::Buffer& buffer() const { return bricks_; }
  const Dims3& brickCount() const { return count_; }
  // The bricks as last written (host-visible buffer), after the frame that wrote them.
  std::vector<BrickRecord> read() const;

 private:
  const vk::Context* ctx_ = nullptr;
  vk::Kernel rangeKernel_, visibilityKernel_;
  vk::Buffer bricks_;
  vk::Buffer prefix_;
  uint32_t prefixEntries_ = 0;
  Dims3 count_{0, 0, 0};
  vk::Sampler nearest_;
};

}  // namespace af::render

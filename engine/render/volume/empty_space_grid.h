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
#include "render/slab_slices.h"
#include "shared/volume_render.h"
#include "vk/buffer.h"
#include "vk/kernel.h"
#include "vk/volume_texture.h"

namespace af::render {

struct BrickRecord {  // the GLSL struct Brick
  float minValue = 0.0f, maxValue = 0.0f, visible = 1.0f, distance = 0.0f;
};

// What makes a brick visible, independently of any ray's state (brick_visibility.comp).
struct BrickCriterion {
  enum Kind : int { All = 0, TransferFunction = 1, IsoValue = 2, Attenuation = 3 } kind = All;
  double a = 0.0, b = 0.0;  // IsoValue: a = iso; Attenuation: mu = a v + b
  double tfValueMin = 0.0, tfValueMax = 1.0;
  bool operator==(const BrickCriterion&) const = default;
};

// Window of the separable distance transform (brick_distance.comp, 3 passes): distances are
// exact up to kDistanceRadius + 1 bricks and capped there, enough to cross the empty margin of
// a 3DRA in a few jumps.
inline constexpr int kDistanceRadius = 15;

Dims3 brickCountFor(const Dims3& volumeDims);
// Blocks of AF_BRICK_MARGIN^3 voxels (block_range.comp): the grid's finest level.
Dims3 blockCountFor(const Dims3& volumeDims);

// The iso search's bounds (surface_bound.comp) per block of AF_BRICK_MARGIN^3 voxels, over the
// block and its 26 neighbours (clamped to the grid): the largest physical value, and the largest
// |v(x + e_i) - v(x)| (physical) of a voxel x there and an axis i (x + e_i inside the grid).
struct SurfaceBoundRecord {  // the GLSL vec2 of raycast.comp's SurfaceBound
  float maxValue = 0.0f, slope = 0.0f;
};
// The same in double on the CPU, for tests.
std::vector<SurfaceBoundRecord> referenceSurfaceBound(const Volume& volume);

// The ranges in double on the CPU, for tests: same bricks, same margin, physical values.
std::vector<BrickRecord> referenceBrickRanges(const Volume& volume);
// The distances brick_distance.comp computes, from the bricks' visible flags: the Chebyshev
// distance in bricks to the nearest visible brick, capped at kDistanceRadius + 1.
std::vector<float> referenceBrickDistances(const std::vector<BrickRecord>& bricks, const Dims3& count);

// The grid's ranges merged factor^3 bricks at a time (min of the minima, max of the maxima):
// coarser bricks for the fused view's slab, which culls slices by the depth of whole bricks.
BrickRange coarsenBrickRanges(const std::vector<BrickRecord>& bricks, const Dims3& count, int factor);

class EmptySpaceGrid {
 public:
  static Result<EmptySpaceGrid> create(const vk::Context& ctx);

  // (Re)allocates for the texture's grid (call between frames) and records the range kernel;
  // a barrier makes the ranges visible to later compute and host reads.
  void recordBuild(VkCommandBuffer cmd, const vk::VolumeTexture& texture);
  // The visibility of every brick under a criterion, then its distance to the nearest visible
  // brick (three separable passes). A transfer-function criterion reads the prefix table
  // (visibilityPrefix) copied into the grid's own buffer by setVisibilityPrefix (between frames).
  void setVisibilityPrefix(const std::vector<uint32_t>& prefix);
  void recordClassify(VkCommandBuffer cmd, const BrickCriterion& criterion);

  // The iso search's bounds (surface_bound.comp, referenceSurfaceBound) of the texture of the
  // last recordBuild, for the iso ray caster's search between samples (render_settings.h,
  // isoRefineStepMm). Built only when asked, once per volume.
  void recordSurfaceBound(VkCommandBuffer cmd, const vk::VolumeTexture& texture);
  bool hasSurfaceBound() const { return surfaceBoundBuilt_; }
  const vk::Buffer& surfaceBound() const { return surfaceBound_; }
  std::vector<SurfaceBoundRecord> readSurfaceBound() const;  // after the frame that built it

  const vk::Buffer& buffer() const { return bricks_; }
  const Dims3& brickCount() const { return count_; }
  const Dims3& blockCount() const { return blockCount_; }
  // The bricks as last written (host-visible buffer), after the frame that wrote them.
  std::vector<BrickRecord> read() const;
  // Builds the ranges of a texture in a submission of its own and reads them back, merged
  // factor^3 bricks at a time (coarsenBrickRanges): the fused view's slab uses this grid too.
  static Result<BrickRange> buildRanges(const vk::Context& ctx, const vk::VolumeTexture& texture, int factor);

 private:
  const vk::Context* ctx_ = nullptr;
  vk::Kernel blockKernel_, rangeKernel_, visibilityKernel_, distanceKernel_, blockGradientKernel_, surfaceBoundKernel_;
  vk::Buffer bricks_, scratch_, blocks_, blockGradients_, surfaceBound_;
  Dims3 blockCount_{0, 0, 0};
  bool surfaceBoundBuilt_ = false;
  vk::Buffer prefix_;
  uint32_t prefixEntries_ = 0;
  Dims3 count_{0, 0, 0};
  vk::Sampler nearest_;
};

}  // namespace af::render

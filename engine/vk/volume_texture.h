// VolumeTexture: a Volume uploaded once as a 3-D image that samplers filter trilinearly.
// Integer volumes become R16_UNORM (exact for uint8/uint16/int16 and the precise filtering
// path on lavapipe, unlike 8-bit formats), float volumes R32_SFLOAT; the rescale is folded
// into valueScale/valueOffset so physical = sample * valueScale + valueOffset.
#pragma once

#include "core/volume.h"
#include "vk/image.h"

namespace af::vk {

class Context;

struct VolumeTexture {
  Image image;
  Dims3 dims;
  double valueScale = 1.0;
  double valueOffset = 0.0;
  Mat4 textureFromWorld;  // world mm -> normalized texture coordinates
};

Result<VolumeTexture> uploadVolume(const Context& ctx, const Volume& volume);

// (voxel + 0.5) / dims: the texel-centre convention of Vulkan samplers.
Mat4 textureFromVoxel(const Dims3& dims);

}  // namespace af::vk

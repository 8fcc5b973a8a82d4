#include "vk/volume_texture.h"

#include <vector>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

Mat4 textureFromVoxel(const Dims3& d) {
  Mat4 m(1.0);
  m[0][0] = 1.0 / double(d.x);
  m[1][1] = 1.0 / double(d.y);
  m[2][2] = 1.0 / double(d.z);
  m[3] = Vec4(0.5 / double(d.x), 0.5 / double(d.y), 0.5 / double(d.z), 1.0);
  return m;
}

Result<VolumeTexture> uploadVolume(const Context& ctx, const Volume& volume) {
  const Dims3& d = volume.dims();
  const uint32_t maxDim = ctx.limits().maxImageDimension3D;
  if (d.x > maxDim || d.y > maxDim || d.z > maxDim)
    return makeError(ErrorCode::Unsupported, "volume of " + std::to_string(d.x) + " x " + std::to_string(d.y) +
                                                 " x " + std::to_string(d.z) + " exceeds the device's 3-D image limit " +
                                                 std::to_string(maxDim));
  const bool isFloat = volume.type() == VoxelType::Float32;
  const VkFormat format = isFloat ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R16_UNORM;
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT |
                                    VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
                                    VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  if (!ctx.supportsFormatFeature(format, need))
    return makeError(ErrorCode::DeviceUnavailable, std::string(ctx.deviceName()) +
                                                       " cannot filter 3-D textures of format " +
                                                       (isFloat ? "R32_SFLOAT" : "R16_UNORM"));
  if (volume.hasNonFinite())
    return makeError(ErrorCode::NumericalFailure, "volume holds NaN or inf voxels; refusing to upload");

  VolumeTexture tex;
  tex.dims = d;
  const double slope = volume.rescaleSlope(), intercept = volume.rescaleIntercept();
  const size_t n = size_t(d.count());
  try {
    tex.image = Image(ctx, {VK_IMAGE_TYPE_3D, format, {uint32_t(d.x), uint32_t(d.y), uint32_t(d.z)},
                            VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT});
    if (isFloat) {
      tex.valueScale = slope;
      tex.valueOffset = intercept;
      uploadImage(ctx, tex.image, volume.bytes().data(), n * 4, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    } else {
      // UNORM sample s = texel / 65535 with texel = stored + bias (int16 shifted to unsigned).
      const double bias = volume.type() == VoxelType::Int16 ? 32768.0 : 0.0;
      std::vector<uint16_t> texels(n);
      if (volume.type() == VoxelType::UInt8) {
        const uint8_t* src = volume.data<uint8_t>();
        for (size_t i = 0; i < n; ++i) texels[i] = src[i];
      } else if (volume.type() == VoxelType::UInt16) {
        const uint16_t* src = volume.data<uint16_t>();
        for (size_t i = 0; i < n; ++i) texels[i] = src[i];
      } else {
        const int16_t* src = volume.data<int16_t>();
        for (size_t i = 0; i < n; ++i) texels[i] = uint16_t(int32_t(src[i]) + 32768);
      }
      tex.valueScale = slope * 65535.0;
      tex.valueOffset = intercept - slope * bias;
      uploadImage(ctx, tex.image, texels.data(), n * 2, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    }
  } catch (const VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("uploading the volume failed: ") + e.what());
  }
  tex.textureFromWorld = textureFromVoxel(d) * volume.voxelFromWorld();
  return tex;
}

}  // namespace af::vk

#include "render/table_texture.h"

#include "vk/commands.h"
#include "vk/context.h"

namespace af::render {

vk::Image uploadTransferTable(const vk::Context& ctx, const std::vector<float>& rgba, uint32_t width, uint32_t height) {
  vk::Image image(ctx, {VK_IMAGE_TYPE_2D, VK_FORMAT_R32G32B32A32_SFLOAT, {width, height, 1},
                        VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT});
  vk::uploadImage(ctx, image, rgba.data(), rgba.size() * sizeof(float), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  return image;
}

}  // namespace af::render

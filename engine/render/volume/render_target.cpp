#include "render/volume/render_target.h"

#include <cstring>
#include <string>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::render {

namespace {
constexpr size_t kBytesPerPixel = 16;
}  // namespace

Result<RenderTarget> RenderTarget::create(const vk::Context& ctx, int width, int height) {
  if (width < 1 || height < 1 || width > kMaxTargetPx || height > kMaxTargetPx)
    return makeError(ErrorCode::InvalidArgument, "render target " + std::to_string(width) + " x " + std::to_string(height) +
                                                     " is outside 1.." + std::to_string(kMaxTargetPx) + " pixels per side");
  RenderTarget t;
  t.ctx_ = &ctx;
  t.width_ = width;
  t.height_ = height;
  try {
    VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                              VK_IMAGE_USAGE_SAMPLED_BIT;
    if (ctx.supportsFormatFeature(kRenderTargetFormat, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT))
      usage |= VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    t.image_ = vk::Image(ctx, {VK_IMAGE_TYPE_2D, kRenderTargetFormat, {uint32_t(width), uint32_t(height), 1}, usage,
                               VK_IMAGE_ASPECT_COLOR_BIT});
    t.readback_ = vk::Buffer(ctx, size_t(width) * height * kBytesPerPixel, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryUse::Readback);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating a render target failed: ") + e.what());
  }
  return t;
}

Status RenderTarget::resize(vk::FrameContext& frame, int width, int height) {
  if (width == width_ && height == height_) return {};
  AF_ASSIGN(RenderTarget next, create(*ctx_, width, height));
  frame.retire(std::move(image_));
  frame.retire(std::move(readback_));
  *this = std::move(next);
  return {};
}

void RenderTarget::recordBeginWrite(VkCommandBuffer cmd) {
  // Earlier reads (a copy out, a sampling pass) finish before the new writes.
  vk::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                   initialized_ ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  initialized_ = true;
}

void RenderTarget::recordEndWrite(VkCommandBuffer cmd) {
  vk::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
}

void RenderTarget::recordBeginColorWrite(VkCommandBuffer cmd) {
  vk::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                   initialized_ ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                   VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  initialized_ = true;
}

void RenderTarget::recordEndColorWrite(VkCommandBuffer cmd) {
  vk::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
                   VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
}

void RenderTarget::recordReadback(VkCommandBuffer cmd) {
  // The copy reads the image in TRANSFER_SRC_OPTIMAL (the layout copies are fastest from on
  // tiled GPUs); it goes back to GENERAL for the next writer.
  vk::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL,
                   VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                   VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {uint32_t(width_), uint32_t(height_), 1};
  vkCmdCopyImageToBuffer(cmd, image_.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.handle(), 1, &region);
  vk::imageBarrier(cmd, image_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                   VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                    VK_ACCESS_2_HOST_READ_BIT);
}

Image RenderTarget::readback() const {
  readback_.invalidate();
  Image image(width_, height_, 4);
  std::memcpy(image.pixels.data(), readback_.mapped(), image.pixels.size() * sizeof(float));
  return image;
}

}  // namespace af::render

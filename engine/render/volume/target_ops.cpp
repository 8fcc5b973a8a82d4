#include "render/volume/target_ops.h"

#include <chrono>

#include "shared/volume_render.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"
#include "volume/upscale.comp.h"

namespace af::render {

namespace {

// Orders this submission's reads and writes after everything the queue ran before (the
// renderer's own submission, waited on by its fence).
void afterEarlierWork(VkCommandBuffer cmd) {
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
}

}  // namespace

Result<std::unique_ptr<TargetOps>> TargetOps::create(const vk::Context& ctx) {
  std::unique_ptr<TargetOps> ops(new TargetOps());
  ops->ctx_ = &ctx;
  try {
    ops->frame_ = vk::FrameContext(ctx);
    using B = vk::BindingType;
    ops->upscale_ = vk::Kernel(ctx, vk::describeKernel("upscale", k_upscale_comp_spv, {B::StorageImage, B::StorageImage},
                                                       sizeof(int32_t) * 4));
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the render-target operations failed: ") + e.what());
  }
  return ops;
}

Result<Image> TargetOps::upscale(RenderTarget& source, RenderTarget& destination, bool readBack) {
  const auto start = std::chrono::steady_clock::now();
  Image out;
  try {
    VkCommandBuffer cmd = frame_.begin();
    afterEarlierWork(cmd);
    destination.recordBeginWrite(cmd);
    const int32_t sizes[4] = {source.width(), source.height(), destination.width(), destination.height()};
    upscale_.dispatch(cmd,
                      {vk::DescriptorRef::storageImage(source.image().view()),
                       vk::DescriptorRef::storageImage(destination.image().view())},
                      sizes, uint32_t((destination.width() + AF_IMAGE_GROUP_SIZE - 1) / AF_IMAGE_GROUP_SIZE),
                      uint32_t((destination.height() + AF_IMAGE_GROUP_SIZE - 1) / AF_IMAGE_GROUP_SIZE));
    destination.recordEndWrite(cmd);
    if (readBack) destination.recordReadback(cmd);
    frame_.submit();
    frame_.wait();
    if (readBack) out = destination.readback();
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("enlarging a render target failed: ") + e.what());
  }
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Result<Image> TargetOps::copyInto(RenderTarget& source, RenderTarget& destination, int x, int y, bool readBack) {
  if (x < 0 || y < 0 || x + source.width() > destination.width() || y + source.height() > destination.height())
    return makeError(ErrorCode::InvalidArgument, "the region " + std::to_string(source.width()) + " x " +
                                                     std::to_string(source.height()) + " at (" + std::to_string(x) +
                                                     ", " + std::to_string(y) + ") does not fit the frame");
  const auto start = std::chrono::steady_clock::now();
  Image out;
  try {
    VkCommandBuffer cmd = frame_.begin();
    afterEarlierWork(cmd);
    // The copy in the transfer layouts (the fast path on tiled GPUs), both back to GENERAL after.
    const VkImage src = source.image().handle(), dst = destination.image().handle();
    vk::imageBarrier(cmd, src, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                     VK_ACCESS_2_TRANSFER_READ_BIT);
    vk::imageBarrier(cmd, dst, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkImageCopy region{};
    region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.dstOffset = {x, y, 0};
    region.extent = {uint32_t(source.width()), uint32_t(source.height()), 1};
    vkCmdCopyImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    vk::imageBarrier(cmd, src, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                     VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
    vk::imageBarrier(cmd, dst, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                     VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
    if (readBack) destination.recordReadback(cmd);
    frame_.submit();
    frame_.wait();
    if (readBack) out = destination.readback();
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("copying a render target failed: ") + e.what());
  }
  lastMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace af::render

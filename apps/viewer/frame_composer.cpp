#include "apps/viewer/frame_composer.h"

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::app {

namespace {
constexpr VkClearColorValue kBackground{{kWindowBackgroundRgb[0], kWindowBackgroundRgb[1], kWindowBackgroundRgb[2], 1.0f}};
}  // namespace

ViewBlit viewBlitOf(const render::RenderTarget* t, const Rect& cell) {
  if (!t) return {};
  return {t->image().handle(), VK_IMAGE_LAYOUT_GENERAL, render::kRenderTargetFormat, t->width(), t->height(), cell};
}

FrameComposer::FrameComposer(const vk::Context& ctx, vk::Swapchain& swapchain, platform::ImGuiLayer& overlay)
    : ctx_(&ctx), swapchain_(&swapchain), overlay_(&overlay), frame_(ctx) {}


void FrameComposer::recordBlit(VkCommandBuffer cmd, const ViewBlit& v, VkImage target) const {
  if (!v.image || v.cell.width <= 0 || v.cell.height <= 0) return;
  VkImageBlit region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.srcOffsets[1] = {v.width, v.height, 1};
  region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.dstOffsets[0] = {v.cell.x, v.cell.y, 0};
  region.dstOffsets[1] = {v.cell.x + v.cell.width, v.cell.y + v.cell.height, 1};
  // One view pixel per window pixel is copied exactly; an enlarged or reduced view is filtered.
  const bool sameSize = v.width == v.cell.width && v.height == v.cell.height;
  const bool linearOk = ctx_->supportsFormatFeature(v.format, VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);
  const VkImageLayout layout = v.layout == VK_IMAGE_LAYOUT_GENERAL ? VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL : v.layout;
  vkCmdBlitImage(cmd, v.image, layout, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region,
                 sameSize || !linearOk ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
}

void FrameComposer::recordUpload(VkCommandBuffer cmd, const ViewBlit& v) {
  if (!v.image || !v.upload) return;
  // The old content is replaced whole; the previous frame's blit read it before this frame began.
  vk::imageBarrier(cmd, v.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {uint32_t(v.width), uint32_t(v.height), 1};
  vkCmdCopyBufferToImage(cmd, v.upload, v.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  vk::imageBarrier(cmd, v.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
}

void FrameComposer::recordViews(VkCommandBuffer cmd, const std::vector<ViewBlit>& views, VkImage target) const {
  // The views were written by earlier submissions (the renderers', each waited for): make
  // their writes visible to the blits. The swapchain image's old content is not needed.
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
  vk::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE,
                   VK_PIPELINE_STAGE_2_CLEAR_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdClearColorImage(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &kBackground, 1, &all);
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT);
  // A render target stays in GENERAL for its compute writers; the blit reads it in
  // TRANSFER_SRC_OPTIMAL (the layout copies are fastest from), and it goes back after.
  auto moveTargets = [&](VkImageLayout from, VkImageLayout to) {
    for (const ViewBlit& v : views)
      if (v.image && v.layout == VK_IMAGE_LAYOUT_GENERAL)
        vk::imageBarrier(cmd, v.image, VK_IMAGE_ASPECT_COLOR_BIT, from, to, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                         VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                         VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
  };
  moveTargets(VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  for (const ViewBlit& v : views) recordUpload(cmd, v);
  for (const ViewBlit& v : views) recordBlit(cmd, v, target);
  moveTargets(VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
  vk::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                   VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
}

Status FrameComposer::warmUp(const vk::Context& ctx, VkFormat format, VkExtent2D extent, const std::vector<ViewBlit>& views) {
  try {
    const vk::Image target(ctx, vk::ImageDesc{VK_IMAGE_TYPE_2D, format, {extent.width, extent.height, 1},
                                              VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                                              VK_IMAGE_ASPECT_COLOR_BIT});
    const FrameComposer recorder(ctx);
    vk::OneShot shot(ctx);
    recorder.recordViews(shot.cmd(), views, target.handle());
    shot.submitAndWait();
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("warming up the window's composition failed: ") + e.what());
  }
  return {};
}

Result<bool> FrameComposer::present(const std::vector<ViewBlit>& views, bool screenshot) {
  frame_.wait();
  AF_ASSIGN(std::optional<vk::SwapchainImage> acquired, swapchain_->acquire());
  if (!acquired) {  // rebuilt: the panels built for this frame are dropped
    overlay_->discardFrame();
    return false;
  }
  const VkExtent2D extent = swapchain_->extent();
  try {
    if (screenshot && readback_.size() < size_t(extent.width) * extent.height * 4)
      readback_ = vk::Buffer(*ctx_, size_t(extent.width) * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryUse::Readback);
    const VkCommandBuffer cmd = frame_.begin();
    const VkImage target = acquired->image;
    recordViews(cmd, views, target);
    overlay_->record(cmd, *acquired);
    VkImageLayout layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    VkPipelineStageFlags2 lastStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkAccessFlags2 lastAccess = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
    if (screenshot) {
      vk::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, lastStage,
                       lastAccess, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
      VkBufferImageCopy region{};
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageExtent = {extent.width, extent.height, 1};
      vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.handle(), 1, &region);
      vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                        VK_ACCESS_2_HOST_READ_BIT);
      layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      lastStage = VK_PIPELINE_STAGE_2_COPY_BIT;
      lastAccess = VK_ACCESS_2_NONE;
    }
    // Presentation follows the semaphore the submission signals: no destination stage.
    vk::imageBarrier(cmd, target, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, lastStage, lastAccess,
                     VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("composing the frame failed: ") + e.what());
  }
  AF_TRY(swapchain_->present(frame_, *acquired));
  screenshotPending_ = screenshot;
  return true;
}

Result<Image> FrameComposer::screenshot() {
  if (!screenshotPending_) return makeError(ErrorCode::InvalidArgument, "no screenshot was taken");
  try {
    frame_.wait();
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("waiting for the screenshot failed: ") + e.what());
  }
  screenshotPending_ = false;
  readback_.invalidate();
  const VkExtent2D e = swapchain_->extent();
  const bool bgr = swapchain_->format() == VK_FORMAT_B8G8R8A8_UNORM;
  Image rgb(int(e.width), int(e.height), 3);
  const uint8_t* px = readback_.as<uint8_t>();
  for (size_t i = 0, n = size_t(e.width) * e.height; i < n; ++i, px += 4)
    for (int c = 0; c < 3; ++c) rgb.pixels[i * 3 + size_t(c)] = float(px[bgr ? 2 - c : c]) / 255.0f;
  return rgb;
}

}  // namespace af::app

// FrameComposer: the viewer's final pass, on the GPU. Each frame acquires a swapchain image,
// clears it, blits every view's offscreen image (a fusion renderer's RGBA8 output or a volume
// render target's RGBA32F) into its cell (format conversion and any scaling in the blit, linear
// filtering when the sizes differ), draws the panels over it (platform/imgui_layer.h) and
// presents it. No frame goes through the CPU; the only readback is the optional screenshot of
// the finished image (--screenshot), copied out of the swapchain image before it is presented.
// One frame in flight (vk::FrameContext): the renderers wait for their own frames, so the
// next frame's rendering may only start once this frame's blits have read their images
// (waitForPreviousFrame, before any view renders).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "apps/viewer/view_layout.h"
#include "core/image.h"
#include "platform/imgui_layer.h"
#include "render/volume/render_target.h"
#include "vk/buffer.h"
#include "vk/frame_context.h"
#include "vk/image.h"
#include "vk/swapchain.h"

namespace af::app {

struct ViewBlit {
  VkImage image = VK_NULL_HANDLE;
  // The layout the image is in and stays in (a GENERAL one is read in TRANSFER_SRC_OPTIMAL).
  VkImageLayout layout = VK_IMAGE_LAYOUT_GENERAL;
  VkFormat format = VK_FORMAT_UNDEFINED;
  int width = 0, height = 0;
  Rect cell;
  // When set: the image's new content (width x height RGBA8, tightly packed), copied in before
  // the blit (the image then ends in TRANSFER_SRC_OPTIMAL, `layout` must say so).
  VkBuffer upload = VK_NULL_HANDLE;
};

// A render target's blit into `cell` (empty for a null target).
ViewBlit viewBlitOf(const render::RenderTarget* target, const Rect& cell);

class FrameComposer {
 public:
  FrameComposer(const vk::Context& ctx, vk::Swapchain& swapchain, platform::ImGuiLayer& overlay);

  void waitForPreviousFrame() { frame_.wait(); }
  // Composes and presents one frame (the panels were built since ImGuiLayer::newFrame). With
  // screenshot true, the finished image is also copied out: screenshot() then returns it (RGB)
  // once this frame has completed. False when the swapchain was out of date (no frame shown).
  Result<bool> present(const std::vector<ViewBlit>& views, bool screenshot);
  Result<Image> screenshot();
  // The blits and uploads of a frame of these views, into an image of the swapchain's format and
  // size instead of a swapchain image, waited for: the first frame composed on a new device then
  // does not pay lavapipe's shader compilation for each blit (its variants are made at first use;
  // measured: the first frame on a rebuilt window device at seed size took 165 ms). Any thread
  // that owns the device (the window's recovery, before handing the device over).
  static Status warmUp(const vk::Context& ctx, VkFormat format, VkExtent2D extent, const std::vector<ViewBlit>& views);

 private:
  explicit FrameComposer(const vk::Context& ctx) : ctx_(&ctx), swapchain_(nullptr), overlay_(nullptr) {}  // warmUp's recorder
  void recordViews(VkCommandBuffer cmd, const std::vector<ViewBlit>& views, VkImage target) const;
  void recordBlit(VkCommandBuffer cmd, const ViewBlit& v, VkImage target) const;
  static void recordUpload(VkCommandBuffer cmd, const ViewBlit& v);

  const vk::Context* ctx_;
  vk::Swapchain* swapchain_;
  platform::ImGuiLayer* overlay_;
  vk::Buffer readback_;     // before frame_: destroyed after the frame that copies into it was waited for
  vk::FrameContext frame_;  // its destructor waits for the last frame
  bool screenshotPending_ = false;
};

}  // namespace af::app

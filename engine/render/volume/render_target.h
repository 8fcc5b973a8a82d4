// RenderTarget: an RGBA float image a renderer writes into, separate from the renderer, of any
// size per frame (reduced-resolution frames while the camera moves, tiles, stereo eyes).
// The image stays in VK_IMAGE_LAYOUT_GENERAL: compute kernels store to it, transfers copy it
// out (readback, or a blit to a swapchain).
#pragma once

#include <vulkan/vulkan.h>

#include "core/image.h"
#include "core/result.h"
#include "vk/buffer.h"
#include "vk/frame_context.h"
#include "vk/image.h"

namespace af::vk {
class Context;
}

namespace af::render {

inline constexpr int kMaxTargetPx = 16384;
inline constexpr VkFormat kRenderTargetFormat = VK_FORMAT_R32G32B32A32_SFLOAT;

class RenderTarget {
 public:
  static Result<RenderTarget> create(const vk::Context& ctx, int width, int height);
  // A new image when the size changes; the old one is retired into `frame`, so commands
  // already recorded with it keep it alive until they have run.
  Status resize(vk::FrameContext& frame, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  const vk::Image& image() const { return image_; }

  // Records what must precede a compute shader's writes (the first use moves the image out of
  // UNDEFINED) and what makes them visible to a transfer or a later shader read.
  void recordBeginWrite(VkCommandBuffer cmd);
  void recordEndWrite(VkCommandBuffer cmd);
  // The same around rendering into the image as a colour attachment (texture slicing).
  void recordBeginColorWrite(VkCommandBuffer cmd);
  void recordEndColorWrite(VkCommandBuffer cmd);
  // Records the copy into the host-visible readback buffer (after recordEndWrite).
  void recordReadback(VkCommandBuffer cmd);
  // The copied pixels (4 channels, row 0 at the top), valid after the frame's fence.
  Image readback() const;

 private:
  const vk::Context* ctx_ = nullptr;
  int width_ = 0, height_ = 0;
  vk::Image image_;
  vk::Buffer readback_;
  bool initialized_ = false;  // the image has left VK_IMAGE_LAYOUT_UNDEFINED
};

}  // namespace af::render

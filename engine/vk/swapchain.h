// Swapchain: the images a window shows, filled on the GPU. A frame acquires an image, records
// into it whatever composes the frame (blits of offscreen render targets, an overlay render
// pass) in a FrameContext's command buffer, and present() submits that buffer (waiting for the
// acquisition, signalling the image's present semaphore, fencing the frame) and queues the
// image (FIFO: paced by the display). Nothing goes through the CPU. The images are colour
// attachments, transfer destinations and transfer sources (a screenshot reads one back).
// An out-of-date or suboptimal swapchain is rebuilt at the next acquire(); generation() counts
// rebuilds, so owners of per-image objects (framebuffers) know when to remake them.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/result.h"
#include "vk/frame_context.h"

namespace af::vk {

class Context;

struct SwapchainImage {
  uint32_t index = 0;
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

class Swapchain {
 public:
  // Fails with DeviceUnavailable when the device's queue cannot present to the surface or the
  // surface offers no 8-bit RGBA/BGRA format usable as a colour attachment and transfer
  // source and destination.
  static Result<std::unique_ptr<Swapchain>> create(const Context& ctx, VkSurfaceKHR surface, uint32_t width,
                                                   uint32_t height);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // The next image, or nullopt when the swapchain was out of date (it is rebuilt: skip the
  // frame). Call after the previous frame's fence (FrameContext::wait), before recording.
  // DeviceLost when a Vulkan call fails.
  Result<std::optional<SwapchainImage>> acquire();
  // Submits the frame's recorded commands (which leave the image in PRESENT_SRC_KHR) and
  // presents the image. DeviceLost when a Vulkan call fails.
  Status present(FrameContext& frame, const SwapchainImage& image);

  VkExtent2D extent() const { return extent_; }
  VkFormat format() const { return format_; }
  uint32_t imageCount() const { return uint32_t(images_.size()); }
  uint32_t minImageCount() const { return minImageCount_; }
  VkImageView view(uint32_t index) const { return views_[index]; }
  uint64_t generation() const { return generation_; }

 private:
  Swapchain(const Context& ctx, VkSurfaceKHR surface) : ctx_(&ctx), surface_(surface) {}
  void build(uint32_t width, uint32_t height);  // throws VulkanError
  void destroySwapchain();

  const Context* ctx_;
  VkSurfaceKHR surface_;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkExtent2D extent_{0, 0};
  uint32_t minImageCount_ = 2;
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
  std::vector<VkSemaphore> presentReady_;  // one per image: signalled by the frame, waited by present
  VkSemaphore acquired_ = VK_NULL_HANDLE;  // one frame in flight: reused once its frame's fence signalled
  bool rebuild_ = false;
  uint64_t generation_ = 0;
};

}  // namespace af::vk

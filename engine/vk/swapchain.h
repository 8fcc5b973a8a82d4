// Swapchain: presents CPU-side RGBA8 frames (the fusion renderer's output) on a surface that the
// platform layer created. Each present acquires an image, copies the pixels into it from a
// staging buffer and queues it (FIFO: paced by the display). One frame in flight; an
// out-of-date or suboptimal swapchain is rebuilt on the next present.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "core/result.h"
#include "vk/buffer.h"

namespace af::vk {

class Context;

class Swapchain {
 public:
  // Fails with DeviceUnavailable when the device's queue cannot present to the surface or the
  // surface offers no 8-bit RGBA/BGRA format that can be a transfer destination.
  static Result<std::unique_ptr<Swapchain>> create(const Context& ctx, VkSurfaceKHR surface, uint32_t width,
                                                   uint32_t height);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // rgba: width x height pixels, 4 bytes each, rows top to bottom. The part that fits the
  // swapchain's extent is shown. DeviceLost when a Vulkan call fails.
  Status present(const uint8_t* rgba, uint32_t width, uint32_t height);
  VkExtent2D extent() const { return extent_; }

 private:
  Swapchain(const Context& ctx, VkSurfaceKHR surface) : ctx_(&ctx), surface_(surface) {}
  void build(uint32_t width, uint32_t height);  // throws VulkanError
  void destroySwapchain();

  const Context* ctx_;
  VkSurfaceKHR surface_;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  bool bgr_ = false;  // the surface format is B8G8R8A8: swap red and blue when staging
  VkExtent2D extent_{0, 0};
  std::vector<VkImage> images_;
  std::vector<VkSemaphore> presentReady_;  // one per image: signalled by the copy, waited by present
  VkSemaphore acquired_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  bool submitted_ = false;  // fence_ belongs to a submission that has not been waited on
  bool rebuild_ = false;
  Buffer staging_;
};

}  // namespace af::vk

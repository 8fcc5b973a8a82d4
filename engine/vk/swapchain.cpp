#include "vk/swapchain.h"

#include <algorithm>
#include <cstring>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

Result<std::unique_ptr<Swapchain>> Swapchain::create(const Context& ctx, VkSurfaceKHR surface, uint32_t width,
                                                     uint32_t height) {
  VkBool32 supported = VK_FALSE;
  vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice(), ctx.queueFamily(), surface, &supported);
  if (!supported) return makeError(ErrorCode::DeviceUnavailable, ctx.deviceName() + " cannot present to this window");
  std::unique_ptr<Swapchain> s(new Swapchain(ctx, surface));
  try {
    VkSemaphoreCreateInfo semaphoreInfo{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VK_CHECK(vkCreateSemaphore(ctx.device(), &semaphoreInfo, nullptr, &s->acquired_));
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(ctx.device(), &fenceInfo, nullptr, &s->fence_));
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = ctx.commandPool();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &s->cmd_));
    s->build(width, height);
  } catch (const VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the swapchain failed: ") + e.what());
  }
  if (s->format_ == VK_FORMAT_UNDEFINED)
    return makeError(ErrorCode::DeviceUnavailable, "the window offers no 8-bit RGBA or BGRA format to copy into");
  return s;
}

void Swapchain::build(uint32_t width, uint32_t height) {
  VkDevice device = ctx_->device();
  VkSurfaceCapabilitiesKHR caps;
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_->physicalDevice(), surface_, &caps));
  uint32_t n = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_->physicalDevice(), surface_, &n, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(n);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_->physicalDevice(), surface_, &n, formats.data()));
  format_ = VK_FORMAT_UNDEFINED;
  VkColorSpaceKHR colorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  for (const VkSurfaceFormatKHR& f : formats)
    if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) {
      format_ = f.format;
      colorSpace = f.colorSpace;
      break;
    }
  if (format_ == VK_FORMAT_UNDEFINED || !(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT)) {
    format_ = VK_FORMAT_UNDEFINED;
    return;
  }
  bgr_ = format_ == VK_FORMAT_B8G8R8A8_UNORM;
  extent_ = caps.currentExtent.width != UINT32_MAX
                ? caps.currentExtent
                : VkExtent2D{std::clamp(width, caps.minImageExtent.width, caps.maxImageExtent.width),
                             std::clamp(height, caps.minImageExtent.height, caps.maxImageExtent.height)};
  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface_;
  info.minImageCount = caps.maxImageCount == 0 ? caps.minImageCount + 1 : std::min(caps.minImageCount + 1, caps.maxImageCount);
  info.imageFormat = format_;
  info.imageColorSpace = colorSpace;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  info.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always available; paced by the display
  info.clipped = VK_TRUE;
  info.oldSwapchain = swapchain_;
  VkSwapchainKHR created = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSwapchainKHR(device, &info, nullptr, &created));
  destroySwapchain();
  swapchain_ = created;
  VK_CHECK(vkGetSwapchainImagesKHR(device, swapchain_, &n, nullptr));
  images_.resize(n);
  VK_CHECK(vkGetSwapchainImagesKHR(device, swapchain_, &n, images_.data()));
  VkSemaphoreCreateInfo semaphoreInfo{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  presentReady_.assign(n, VK_NULL_HANDLE);
  for (VkSemaphore& s : presentReady_) VK_CHECK(vkCreateSemaphore(device, &semaphoreInfo, nullptr, &s));
  const size_t bytes = size_t(extent_.width) * extent_.height * 4;
  if (staging_.size() < bytes) staging_ = Buffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
  rebuild_ = false;
}

void Swapchain::destroySwapchain() {
  VkDevice device = ctx_->device();
  for (VkSemaphore s : presentReady_) vkDestroySemaphore(device, s, nullptr);
  presentReady_.clear();
  images_.clear();
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

Swapchain::~Swapchain() {
  VkDevice device = ctx_->device();
  if (submitted_) vkWaitForFences(device, 1, &fence_, VK_TRUE, UINT64_MAX);
  vkQueueWaitIdle(ctx_->queue());  // the last present may still read an image
  destroySwapchain();
  if (cmd_) vkFreeCommandBuffers(device, ctx_->commandPool(), 1, &cmd_);
  if (fence_) vkDestroyFence(device, fence_, nullptr);
  if (acquired_) vkDestroySemaphore(device, acquired_, nullptr);
}

Status Swapchain::present(const uint8_t* rgba, uint32_t width, uint32_t height) {
  VkDevice device = ctx_->device();
  try {
    if (submitted_) {
      VK_CHECK(vkWaitForFences(device, 1, &fence_, VK_TRUE, UINT64_MAX));
      submitted_ = false;
    }
    if (rebuild_) {
      VK_CHECK(vkQueueWaitIdle(ctx_->queue()));
      build(width, height);
      if (format_ == VK_FORMAT_UNDEFINED) return makeError(ErrorCode::DeviceUnavailable, "the window lost its usable formats");
    }
    uint32_t index = 0;
    const VkResult acquire = vkAcquireNextImageKHR(device, swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
    if (acquire == VK_ERROR_OUT_OF_DATE_KHR) {
      rebuild_ = true;  // nothing was acquired: try again next frame
      return {};
    }
    if (acquire != VK_SUCCESS && acquire != VK_SUBOPTIMAL_KHR) throw VulkanError(acquire, "vkAcquireNextImageKHR", __FILE__, __LINE__);
    if (acquire == VK_SUBOPTIMAL_KHR) rebuild_ = true;

    // Stage the part of the frame that fits, in the swapchain's channel order.
    const uint32_t w = std::min(width, extent_.width), h = std::min(height, extent_.height);
    uint8_t* dst = static_cast<uint8_t*>(staging_.mapped());
    std::memset(dst, 0, size_t(extent_.width) * extent_.height * 4);
    for (uint32_t y = 0; y < h; ++y) {
      const uint8_t* src = rgba + size_t(y) * width * 4;
      uint8_t* row = dst + size_t(y) * extent_.width * 4;
      if (!bgr_) {
        std::memcpy(row, src, size_t(w) * 4);
      } else {
        for (uint32_t x = 0; x < w; ++x) {
          row[4 * x] = src[4 * x + 2];
          row[4 * x + 1] = src[4 * x + 1];
          row[4 * x + 2] = src[4 * x];
          row[4 * x + 3] = 255;
        }
      }
    }
    VK_CHECK(vkResetFences(device, 1, &fence_));
    VK_CHECK(vkResetCommandBuffer(cmd_, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd_, &begin));
    imageBarrier(cmd_, images_[index], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                 VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.bufferRowLength = extent_.width;
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyBufferToImage(cmd_, staging_.handle(), images_[index], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    imageBarrier(cmd_, images_[index], VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                 VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE);
    VK_CHECK(vkEndCommandBuffer(cmd_));

    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = acquired_;
    wait.stageMask = VK_PIPELINE_STAGE_2_COPY_BIT;  // the copy waits for the image
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = presentReady_[index];
    signal.stageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = cmd_;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = 1;
    submit.pWaitSemaphoreInfos = &wait;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &signal;
    VK_CHECK(vkQueueSubmit2(ctx_->queue(), 1, &submit, fence_));
    submitted_ = true;

    VkPresentInfoKHR presentInfo{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    presentInfo.waitSemaphoreCount = 1;
    presentInfo.pWaitSemaphores = &presentReady_[index];
    presentInfo.swapchainCount = 1;
    presentInfo.pSwapchains = &swapchain_;
    presentInfo.pImageIndices = &index;
    const VkResult presented = vkQueuePresentKHR(ctx_->queue(), &presentInfo);
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) rebuild_ = true;
    else if (presented != VK_SUCCESS) throw VulkanError(presented, "vkQueuePresentKHR", __FILE__, __LINE__);
  } catch (const VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("presenting a frame failed: ") + e.what());
  }
  return {};
}

}  // namespace af::vk

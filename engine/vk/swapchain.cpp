#include "vk/swapchain.h"

#include <algorithm>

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
    s->build(width, height);
  } catch (const VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the swapchain failed: ") + e.what());
  }
  if (s->format_ == VK_FORMAT_UNDEFINED)
    return makeError(ErrorCode::DeviceUnavailable,
                     "the window offers no 8-bit RGBA or BGRA format to render, copy into and read back");
  return s;
}

namespace {
constexpr VkImageUsageFlags kUsage =
    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
}  // namespace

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
  // UNORM, not SRGB: the renderers' 8-bit output is already display-encoded, and blits and the
  // overlay must store it unchanged.
  for (const VkSurfaceFormatKHR& f : formats)
    if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) {
      format_ = f.format;
      colorSpace = f.colorSpace;
      break;
    }
  if (format_ == VK_FORMAT_UNDEFINED || (caps.supportedUsageFlags & kUsage) != kUsage) {
    format_ = VK_FORMAT_UNDEFINED;
    return;
  }
  extent_ = caps.currentExtent.width != UINT32_MAX
                ? caps.currentExtent
                : VkExtent2D{std::clamp(width, caps.minImageExtent.width, caps.maxImageExtent.width),
                             std::clamp(height, caps.minImageExtent.height, caps.maxImageExtent.height)};
  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface_;
  minImageCount_ = std::max(2u, caps.minImageCount);
  info.minImageCount = caps.maxImageCount == 0 ? caps.minImageCount + 1 : std::min(caps.minImageCount + 1, caps.maxImageCount);
  info.imageFormat = format_;
  info.imageColorSpace = colorSpace;
  info.imageExtent = extent_;
  info.imageArrayLayers = 1;
  info.imageUsage = kUsage;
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
  views_.assign(n, VK_NULL_HANDLE);
  for (uint32_t i = 0; i < n; ++i) {
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = images_[i];
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format_;
    view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(device, &view, nullptr, &views_[i]));
  }
  VkSemaphoreCreateInfo semaphoreInfo{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  presentReady_.assign(n, VK_NULL_HANDLE);
  for (VkSemaphore& s : presentReady_) VK_CHECK(vkCreateSemaphore(device, &semaphoreInfo, nullptr, &s));
  rebuild_ = false;
  ++generation_;
}

void Swapchain::destroySwapchain() {
  VkDevice device = ctx_->device();
  for (VkSemaphore s : presentReady_) vkDestroySemaphore(device, s, nullptr);
  presentReady_.clear();
  for (VkImageView v : views_) vkDestroyImageView(device, v, nullptr);
  views_.clear();
  images_.clear();
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

Swapchain::~Swapchain() {
  // The last present may still read an image; presentation has no fence to wait on.
  vkQueueWaitIdle(ctx_->queue());
  destroySwapchain();
  if (acquired_) vkDestroySemaphore(ctx_->device(), acquired_, nullptr);
}

Result<std::optional<SwapchainImage>> Swapchain::acquire() {
  VkDevice device = ctx_->device();
  try {
    if (rebuild_) {
      // Presentation has no fence: the old images may still be read by a queued present.
      VK_CHECK(vkQueueWaitIdle(ctx_->queue()));
      build(extent_.width, extent_.height);
      if (format_ == VK_FORMAT_UNDEFINED) return makeError(ErrorCode::DeviceUnavailable, "the window lost its usable formats");
    }
    uint32_t index = 0;
    const VkResult r = vkAcquireNextImageKHR(device, swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
      rebuild_ = true;  // nothing was acquired: try again next frame
      return std::optional<SwapchainImage>();
    }
    if (r != VK_SUCCESS && r != VK_SUBOPTIMAL_KHR) throw VulkanError(r, "vkAcquireNextImageKHR", __FILE__, __LINE__);
    if (r == VK_SUBOPTIMAL_KHR) rebuild_ = true;
    return std::optional<SwapchainImage>(SwapchainImage{index, images_[index], views_[index]});
  } catch (const VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("acquiring a swapchain image failed: ") + e.what());
  }
}

Status Swapchain::present(FrameContext& frame, const SwapchainImage& image) {
  try {
    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = acquired_;
    // Every write to the image (blits, the overlay pass) waits for its acquisition.
    wait.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = presentReady_[image.index];
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    frame.submit(&wait, &signal);

    VkPresentInfoKHR presentInfo{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    presentInfo.waitSemaphoreCount = 1;
    presentInfo.pWaitSemaphores = &presentReady_[image.index];
    presentInfo.swapchainCount = 1;
    presentInfo.pSwapchains = &swapchain_;
    presentInfo.pImageIndices = &image.index;
    const VkResult presented = vkQueuePresentKHR(ctx_->queue(), &presentInfo);
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) rebuild_ = true;
    else if (presented != VK_SUCCESS) throw VulkanError(presented, "vkQueuePresentKHR", __FILE__, __LINE__);
  } catch (const VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("presenting a frame failed: ") + e.what());
  }
  return {};
}

}  // namespace af::vk

// Image: move-only owner of a 2-D or 3-D VkImage, its memory and a full view (plus a
// stencil-only view for depth-stencil images, which input attachments and samplers need).
// Sampler: move-only owner of a VkSampler.
#pragma once

#include <vulkan/vulkan.h>

#include <utility>

namespace af::vk {

class Context;

struct ImageDesc {
  VkImageType type = VK_IMAGE_TYPE_2D;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkExtent3D extent{1, 1, 1};
  VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

class Image {
 public:
  Image() = default;
  Image(const Context& ctx, const ImageDesc& desc);
  ~Image() { reset(); }
  Image(Image&& o) noexcept { *this = std::move(o); }
  Image& operator=(Image&& o) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  VkImageView stencilView() const { return stencilView_; }  // null unless the image has a stencil aspect
  const ImageDesc& desc() const { return desc_; }
  void reset();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkImage image_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  VkImageView stencilView_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  ImageDesc desc_;
};

class Sampler {
 public:
  Sampler() = default;
  Sampler(const Context& ctx, const VkSamplerCreateInfo& info);
  // Linear (or nearest) filtering with clamp-to-edge on every axis: the volume sampler whose
  // behaviour core/sampling.h reproduces in double.
  static Sampler clampToEdge(const Context& ctx, VkFilter filter);
  ~Sampler() { reset(); }
  Sampler(Sampler&& o) noexcept { *this = std::move(o); }
  Sampler& operator=(Sampler&& o) noexcept;
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;
  VkSampler handle() const { return sampler_; }
  void reset();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace af::vk

// Push-descriptor layouts and writes shared by compute kernels and graphics pipelines, so the
// descriptor plumbing exists once (VK_KHR_push_descriptor: no pools or sets to manage).
#pragma once

#include <vulkan/vulkan.h>

#include <initializer_list>
#include <string>
#include <vector>

namespace af::vk {

class Context;
class Buffer;

enum class BindingType { StorageBuffer, UniformBuffer, StorageImage, CombinedImageSampler, InputAttachment };

VkDescriptorType descriptorType(BindingType type);

// What one binding points at for a draw or dispatch.
struct DescriptorRef {
  BindingType type;
  VkDescriptorBufferInfo buffer{};
  VkDescriptorImageInfo image{};
  static DescriptorRef storageBuffer(const Buffer& b);
  static DescriptorRef uniformBuffer(const Buffer& b);
  static DescriptorRef sampledImage(VkImageView view, VkSampler sampler,
                                    VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  static DescriptorRef storageImage(VkImageView view, VkImageLayout layout = VK_IMAGE_LAYOUT_GENERAL);
  static DescriptorRef inputAttachment(VkImageView view,
                                       VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
};

// Owns a push-descriptor set layout and the pipeline layout built on it (plus one push-constant
// range for `stages`).
class PipelineLayout {
 public:
  PipelineLayout() = default;
  PipelineLayout(const Context& ctx, const std::vector<BindingType>& bindings, VkShaderStageFlags stages,
                 uint32_t pushConstantBytes);
  ~PipelineLayout() { reset(); }
  PipelineLayout(PipelineLayout&& o) noexcept { *this = std::move(o); }
  PipelineLayout& operator=(PipelineLayout&& o) noexcept;
  PipelineLayout(const PipelineLayout&) = delete;
  PipelineLayout& operator=(const PipelineLayout&) = delete;

  VkPipelineLayout handle() const { return layout_; }
  // Checks refs against the layout's binding types (a mismatch is a programming error: throws
  // std::logic_error naming `what`), pushes them, then the constants.
  void push(VkCommandBuffer cmd, VkPipelineBindPoint bindPoint, std::initializer_list<DescriptorRef> refs,
            const void* pushConstants, const std::string& what) const;
  void reset();

 private:
  const Context* ctx_ = nullptr;
  std::vector<BindingType> bindings_;
  VkShaderStageFlags stages_ = 0;
  uint32_t pushConstantBytes_ = 0;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
};

// Creates a shader module (caller destroys it after pipeline creation).
VkShaderModule createShaderModule(const Context& ctx, const uint32_t* spirv, size_t bytes);

// Specialization constants: constant_id i gets values[i].
struct Specialization {
  explicit Specialization(const std::vector<uint32_t>& values);
  const VkSpecializationInfo* info() const { return values_.empty() ? nullptr : &info_; }

 private:
  std::vector<uint32_t> values_;
  std::vector<VkSpecializationMapEntry> entries_;
  VkSpecializationInfo info_{};
};

}  // namespace af::vk

// Kernel: a compute pipeline built from one description (embedded SPIR-V, bindings, push
// constant size, specialization constants). Descriptors are pushed per dispatch
// (VK_KHR_push_descriptor), so no pools or sets are copied around the code base.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace af::vk {

class Context;
class Buffer;

enum class BindingType { StorageBuffer, UniformBuffer, StorageImage, CombinedImageSampler };

struct KernelDesc {
  std::string name;
  const uint32_t* spirv = nullptr;
  size_t spirvBytes = 0;
  std::vector<BindingType> bindings;     // binding i of set 0
  uint32_t pushConstantBytes = 0;
  std::vector<uint32_t> specialization;  // constant_id i gets value i
};

// What one binding points at for a dispatch.
struct DescriptorRef {
  BindingType type;
  VkDescriptorBufferInfo buffer{};
  VkDescriptorImageInfo image{};
  static DescriptorRef storageBuffer(const Buffer& b);
  static DescriptorRef uniformBuffer(const Buffer& b);
  static DescriptorRef sampledImage(VkImageView view, VkSampler sampler,
                                    VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  static DescriptorRef storageImage(VkImageView view, VkImageLayout layout = VK_IMAGE_LAYOUT_GENERAL);
};

VkDescriptorType descriptorType(BindingType type);

class Kernel {
 public:
  Kernel() = default;
  Kernel(const Context& ctx, const KernelDesc& desc);
  ~Kernel() { reset(); }
  Kernel(Kernel&& o) noexcept { *this = std::move(o); }
  Kernel& operator=(Kernel&& o) noexcept;
  Kernel(const Kernel&) = delete;
  Kernel& operator=(const Kernel&) = delete;

  // Binds the pipeline, pushes the descriptors (in binding order) and constants, dispatches.
  void dispatch(VkCommandBuffer cmd, std::initializer_list<DescriptorRef> refs, const void* pushConstants,
                uint32_t groupsX, uint32_t groupsY = 1, uint32_t groupsZ = 1) const;
  const std::string& name() const { return name_; }
  void reset();

 private:
  const Context* ctx_ = nullptr;
  std::string name_;
  std::vector<BindingType> bindings_;
  uint32_t pushConstantBytes_ = 0;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace af::vk

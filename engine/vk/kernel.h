// Kernel: a compute pipeline built from one description (embedded SPIR-V, bindings, push
// constant size, specialization constants). Descriptors are pushed per dispatch.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "vk/descriptors.h"

namespace af::vk {

class Context;

struct KernelDesc {
  std::string name;
  const uint32_t* spirv = nullptr;
  size_t spirvBytes = 0;
  std::vector<BindingType> bindings;     // binding i of set 0
  uint32_t pushConstantBytes = 0;
  std::vector<uint32_t> specialization;  // constant_id i gets value i
};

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
  VkDevice device_ = VK_NULL_HANDLE;
  std::string name_;
  PipelineLayout layout_;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace af::vk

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
#include "vk/pipeline_object.h"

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

// The description of a kernel from its embedded SPIR-V array (the generated k_<name>_spv).
template <size_t N>
KernelDesc describeKernel(std::string name, const uint32_t (&spirv)[N], std::vector<BindingType> bindings,
                          uint32_t pushConstantBytes = 0, std::vector<uint32_t> specialization = {}) {
  return {std::move(name), spirv, sizeof(spirv), std::move(bindings), pushConstantBytes, std::move(specialization)};
}

class Kernel : public PipelineObject {
 public:
  Kernel() = default;
  Kernel(const Context& ctx, const KernelDesc& desc);

  // Binds the pipeline, pushes the descriptors (in binding order) and constants, dispatches.
  void dispatch(VkCommandBuffer cmd, std::initializer_list<DescriptorRef> refs, const void* pushConstants,
                uint32_t groupsX, uint32_t groupsY = 1, uint32_t groupsZ = 1) const;
};

}  // namespace af::vk

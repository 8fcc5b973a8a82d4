// PipelineObject: what compute kernels and graphics pipelines share: the device, a name for
// messages, the push-descriptor pipeline layout and the VkPipeline, with move-only ownership.
#pragma once

#include <vulkan/vulkan.h>

#include <string>

#include "vk/descriptors.h"

namespace af::vk {

class PipelineObject {
 public:
  const std::string& name() const { return name_; }
  bool valid() const { return pipeline_ != VK_NULL_HANDLE; }
  void reset();

 protected:
  PipelineObject() = default;
  PipelineObject(VkDevice device, std::string name, PipelineLayout layout)
      : device_(device), name_(std::move(name)), layout_(std::move(layout)) {}
  ~PipelineObject() { reset(); }
  PipelineObject(PipelineObject&& o) noexcept { *this = std::move(o); }
  PipelineObject& operator=(PipelineObject&& o) noexcept;
  PipelineObject(const PipelineObject&) = delete;
  PipelineObject& operator=(const PipelineObject&) = delete;

  // Takes the result of vkCreate*Pipelines (through the fault injector): on failure releases
  // whatever was created and throws VulkanError naming `call` and the pipeline.
  void adoptCreated(VkResult result, const char* call);

  VkDevice device_ = VK_NULL_HANDLE;
  std::string name_;
  PipelineLayout layout_;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace af::vk

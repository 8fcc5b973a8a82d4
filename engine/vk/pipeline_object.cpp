#include "vk/pipeline_object.h"

#include <utility>

#include "vk/vk_check.h"

namespace af::vk {

PipelineObject& PipelineObject::operator=(PipelineObject&& o) noexcept {
  if (this != &o) {
    reset();
    device_ = std::exchange(o.device_, VK_NULL_HANDLE);
    name_ = std::move(o.name_);
    layout_ = std::move(o.layout_);
    pipeline_ = std::exchange(o.pipeline_, VK_NULL_HANDLE);
  }
  return *this;
}

void PipelineObject::adoptCreated(VkResult result, const char* call) {
  result = applyInjectedShaderBuildFault(applyInjectedFault(result));
  if (result >= 0) return;
  if (pipeline_) vkDestroyPipeline(device_, pipeline_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  throw VulkanError(result, std::string(call) + "(" + name_ + ")", __FILE__, __LINE__);
}

void PipelineObject::reset() {
  if (device_ && pipeline_) vkDestroyPipeline(device_, pipeline_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_.reset();
  device_ = VK_NULL_HANDLE;
}

}  // namespace af::vk

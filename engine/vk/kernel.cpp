#include "vk/kernel.h"

#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

Kernel::Kernel(const Context& ctx, const KernelDesc& desc)
    : PipelineObject(ctx.device(), desc.name,
                     PipelineLayout(ctx, desc.bindings, VK_SHADER_STAGE_COMPUTE_BIT, desc.pushConstantBytes)) {
  const VkShaderModule module = createShaderModule(ctx, desc.spirv, desc.spirvBytes);
  const Specialization spec(desc.specialization);
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = spec.info();
  info.layout = layout_.handle();
  const VkResult r = vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_);
  vkDestroyShaderModule(device_, module, nullptr);
  adoptCreated(r, "vkCreateComputePipelines");
}

void Kernel::dispatch(VkCommandBuffer cmd, std::initializer_list<DescriptorRef> refs, const void* push,
                      uint32_t gx, uint32_t gy, uint32_t gz) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  layout_.push(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, refs, push, "kernel " + name_);
  vkCmdDispatch(cmd, gx, gy, gz);
}


}  // namespace af::vk

#include "vk/kernel.h"

#include <stdexcept>

#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

VkDescriptorType descriptorType(BindingType type) {
  switch (type) {
    case BindingType::StorageBuffer: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    case BindingType::UniformBuffer: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    case BindingType::StorageImage: return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    case BindingType::CombinedImageSampler: return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  }
  return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

DescriptorRef DescriptorRef::storageBuffer(const Buffer& b) {
  DescriptorRef r{BindingType::StorageBuffer};
  r.buffer = {b.handle(), 0, VK_WHOLE_SIZE};
  return r;
}
DescriptorRef DescriptorRef::uniformBuffer(const Buffer& b) {
  DescriptorRef r{BindingType::UniformBuffer};
  r.buffer = {b.handle(), 0, VK_WHOLE_SIZE};
  return r;
}
DescriptorRef DescriptorRef::sampledImage(VkImageView view, VkSampler sampler, VkImageLayout layout) {
  DescriptorRef r{BindingType::CombinedImageSampler};
  r.image = {sampler, view, layout};
  return r;
}
DescriptorRef DescriptorRef::storageImage(VkImageView view, VkImageLayout layout) {
  DescriptorRef r{BindingType::StorageImage};
  r.image = {VK_NULL_HANDLE, view, layout};
  return r;
}

Kernel::Kernel(const Context& ctx, const KernelDesc& desc)
    : ctx_(&ctx), name_(desc.name), bindings_(desc.bindings), pushConstantBytes_(desc.pushConstantBytes) {
  VkDevice device = ctx.device();
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (uint32_t i = 0; i < desc.bindings.size(); ++i)
    bindings.push_back({i, descriptorType(desc.bindings[i]), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = uint32_t(bindings.size());
  setInfo.pBindings = bindings.data();
  VkShaderModule module = VK_NULL_HANDLE;
  try {
    VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout_));
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.pushConstantBytes};
    VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = 1;
    layoutInfo.pSetLayouts = &setLayout_;
    layoutInfo.pushConstantRangeCount = desc.pushConstantBytes ? 1 : 0;
    layoutInfo.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout_));

    VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    moduleInfo.codeSize = desc.spirvBytes;
    moduleInfo.pCode = desc.spirv;
    VK_CHECK(vkCreateShaderModule(device, &moduleInfo, nullptr, &module));

    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t i = 0; i < desc.specialization.size(); ++i)
      entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
    VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(),
                              desc.specialization.size() * sizeof(uint32_t), desc.specialization.data()};
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
    info.layout = layout_;
    VK_CHECK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_));
  } catch (...) {
    if (module) vkDestroyShaderModule(device, module, nullptr);
    reset();
    throw;
  }
  vkDestroyShaderModule(device, module, nullptr);
}

Kernel& Kernel::operator=(Kernel&& o) noexcept {
  if (this != &o) {
    reset();
    ctx_ = std::exchange(o.ctx_, nullptr);
    name_ = std::move(o.name_);
    bindings_ = std::move(o.bindings_);
    pushConstantBytes_ = o.pushConstantBytes_;
    setLayout_ = std::exchange(o.setLayout_, VK_NULL_HANDLE);
    layout_ = std::exchange(o.layout_, VK_NULL_HANDLE);
    pipeline_ = std::exchange(o.pipeline_, VK_NULL_HANDLE);
  }
  return *this;
}

void Kernel::dispatch(VkCommandBuffer cmd, std::initializer_list<DescriptorRef> refs, const void* push,
                      uint32_t gx, uint32_t gy, uint32_t gz) const {
  if (refs.size() != bindings_.size())
    throw std::logic_error("kernel " + name_ + ": " + std::to_string(refs.size()) + " descriptors for " +
                           std::to_string(bindings_.size()) + " bindings");
  std::vector<VkWriteDescriptorSet> writes;
  writes.reserve(refs.size());
  uint32_t i = 0;
  for (const DescriptorRef& r : refs) {
    if (r.type != bindings_[i])
      throw std::logic_error("kernel " + name_ + ": binding " + std::to_string(i) + " has the wrong type");
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = i++;
    w.descriptorCount = 1;
    w.descriptorType = descriptorType(r.type);
    if (r.type == BindingType::StorageBuffer || r.type == BindingType::UniformBuffer) w.pBufferInfo = &r.buffer;
    else w.pImageInfo = &r.image;
    writes.push_back(w);
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  ctx_->cmdPushDescriptorSet(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, uint32_t(writes.size()),
                             writes.data());
  if (pushConstantBytes_)
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, pushConstantBytes_, push);
  vkCmdDispatch(cmd, gx, gy, gz);
}

void Kernel::reset() {
  if (!ctx_) return;
  VkDevice device = ctx_->device();
  if (pipeline_) vkDestroyPipeline(device, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device, layout_, nullptr);
  if (setLayout_) vkDestroyDescriptorSetLayout(device, setLayout_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  setLayout_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

}  // namespace af::vk

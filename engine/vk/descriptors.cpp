#include "vk/descriptors.h"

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
    case BindingType::InputAttachment: return VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT;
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
DescriptorRef DescriptorRef::inputAttachment(VkImageView view, VkImageLayout layout) {
  DescriptorRef r{BindingType::InputAttachment};
  r.image = {VK_NULL_HANDLE, view, layout};
  return r;
}

PipelineLayout::PipelineLayout(const Context& ctx, const std::vector<BindingType>& bindings,
                               VkShaderStageFlags stages, uint32_t pushConstantBytes)
    : ctx_(&ctx), bindings_(bindings), stages_(stages), pushConstantBytes_(pushConstantBytes) {
  std::vector<VkDescriptorSetLayoutBinding> layoutBindings;
  for (uint32_t i = 0; i < bindings.size(); ++i) {
    const VkShaderStageFlags bindingStages =
        bindings[i] == BindingType::InputAttachment ? VkShaderStageFlags(VK_SHADER_STAGE_FRAGMENT_BIT) : stages;
    layoutBindings.push_back({i, descriptorType(bindings[i]), 1, bindingStages, nullptr});
  }
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  setInfo.bindingCount = uint32_t(layoutBindings.size());
  setInfo.pBindings = layoutBindings.data();
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &setInfo, nullptr, &setLayout_));
  VkPushConstantRange range{stages, 0, pushConstantBytes};
  VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  info.setLayoutCount = 1;
  info.pSetLayouts = &setLayout_;
  info.pushConstantRangeCount = pushConstantBytes ? 1 : 0;
  info.pPushConstantRanges = &range;
  try {
    VK_CHECK(vkCreatePipelineLayout(ctx.device(), &info, nullptr, &layout_));
  } catch (...) {
    reset();
    throw;
  }
}

PipelineLayout& PipelineLayout::operator=(PipelineLayout&& o) noexcept {
  if (this != &o) {
    reset();
    ctx_ = std::exchange(o.ctx_, nullptr);
    bindings_ = std::move(o.bindings_);
    stages_ = o.stages_;
    pushConstantBytes_ = o.pushConstantBytes_;
    setLayout_ = std::exchange(o.setLayout_, VK_NULL_HANDLE);
    layout_ = std::exchange(o.layout_, VK_NULL_HANDLE);
  }
  return *this;
}

void PipelineLayout::push(VkCommandBuffer cmd, VkPipelineBindPoint bindPoint, std::initializer_list<DescriptorRef> refs,
                          const void* pushConstants, const std::string& what) const {
  if (refs.size() != bindings_.size())
    throw std::logic_error(what + ": " + std::to_string(refs.size()) + " descriptors for " +
                           std::to_string(bindings_.size()) + " bindings");
  std::vector<VkWriteDescriptorSet> writes;
  writes.reserve(refs.size());
  uint32_t i = 0;
  for (const DescriptorRef& r : refs) {
    if (r.type != bindings_[i]) throw std::logic_error(what + ": binding " + std::to_string(i) + " has the wrong type");
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = i++;
    w.descriptorCount = 1;
    w.descriptorType = descriptorType(r.type);
    if (r.type == BindingType::StorageBuffer || r.type == BindingType::UniformBuffer) w.pBufferInfo = &r.buffer;
    else w.pImageInfo = &r.image;
    writes.push_back(w);
  }
  if (!writes.empty())
    ctx_->cmdPushDescriptorSet(cmd, bindPoint, layout_, 0, uint32_t(writes.size()), writes.data());
  if (pushConstantBytes_) vkCmdPushConstants(cmd, layout_, stages_, 0, pushConstantBytes_, pushConstants);
}

void PipelineLayout::reset() {
  if (!ctx_) return;
  if (layout_) vkDestroyPipelineLayout(ctx_->device(), layout_, nullptr);
  if (setLayout_) vkDestroyDescriptorSetLayout(ctx_->device(), setLayout_, nullptr);
  layout_ = VK_NULL_HANDLE;
  setLayout_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

VkShaderModule createShaderModule(const Context& ctx, const uint32_t* spirv, size_t bytes) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = bytes;
  info.pCode = spirv;
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(ctx.device(), &info, nullptr, &module));
  return module;
}

Specialization::Specialization(const std::vector<uint32_t>& values) : values_(values) {
  for (uint32_t i = 0; i < values_.size(); ++i) entries_.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
  info_ = {uint32_t(entries_.size()), entries_.data(), values_.size() * sizeof(uint32_t), values_.data()};
}

}  // namespace af::vk

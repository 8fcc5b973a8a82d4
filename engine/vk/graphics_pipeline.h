// GraphicsPipeline: a pipeline for one subpass of a render pass, from one description. Viewport,
// scissor and stencil reference are dynamic, so one pipeline serves every frame size and
// stencil region.
#pragma once

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "vk/descriptors.h"
#include "vk/pipeline_object.h"

namespace af::vk {

class Context;
class RenderPass;

enum class BlendMode {
  None,                // overwrite
  PremultipliedOver,   // back-to-front over operator: dst = src + (1 - src.a) dst
};

struct VertexAttribute {
  uint32_t location;
  VkFormat format;
  uint32_t offset;
};

struct GraphicsPipelineDesc {
  std::string name;
  const uint32_t* vertexSpirv = nullptr;
  size_t vertexBytes = 0;
  const uint32_t* fragmentSpirv = nullptr;
  size_t fragmentBytes = 0;
  uint32_t vertexStride = 0;  // 0: no vertex buffer (full-screen triangle from gl_VertexIndex)
  std::vector<VertexAttribute> attributes;
  VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
  VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  bool dynamicCulling = false;  // cull mode and front face set per draw (vkCmdSetCullMode/FrontFace)
  bool depthTest = false;
  bool depthWrite = false;
  VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
  bool stencilTest = false;
  VkStencilOpState stencil{};  // applied to front and back faces; reference is dynamic
  BlendMode blend = BlendMode::None;
  uint32_t colorAttachments = 1;
  std::vector<BindingType> bindings;
  uint32_t pushConstantBytes = 0;
  std::vector<uint32_t> specialization;  // fragment-stage constants, constant_id i = value i
};

class GraphicsPipeline : public PipelineObject {
 public:
  GraphicsPipeline() = default;
  GraphicsPipeline(const Context& ctx, const GraphicsPipelineDesc& desc, const RenderPass& pass, uint32_t subpass);
  // For dynamic rendering (vkCmdBeginRendering) into colour attachments of these formats.
  GraphicsPipeline(const Context& ctx, const GraphicsPipelineDesc& desc, const std::vector<VkFormat>& colorFormats);

  // Binds the pipeline, pushes descriptors and constants (vertex + fragment stages).
  void bind(VkCommandBuffer cmd, std::initializer_list<DescriptorRef> refs, const void* pushConstants) const;

 private:
  void build(const Context& ctx, const GraphicsPipelineDesc& desc, VkRenderPass pass, uint32_t subpass,
             const void* renderingInfo);
};

// Sets a full-framebuffer viewport (depth 0..1) and scissor.
void setViewport(VkCommandBuffer cmd, uint32_t width, uint32_t height);

}  // namespace af::vk

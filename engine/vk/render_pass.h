// RenderPass and Framebuffer owners built from small descriptions. Subpass dependencies are
// derived from the attachments' use (colour/depth writes of subpass i before reads or writes
// of subpass i+1 at the same pixel: BY_REGION), so callers never write them by hand.
#pragma once

#include <vulkan/vulkan.h>

#include <vector>

namespace af::vk {

class Context;

struct AttachmentDesc {
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_CLEAR;
  VkAttachmentStoreOp store = VK_ATTACHMENT_STORE_OP_STORE;
  VkAttachmentLoadOp stencilLoad = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  VkAttachmentStoreOp stencilStore = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  VkImageLayout initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  bool depthStencil = false;
};

struct SubpassDesc {
  std::vector<uint32_t> colors;  // attachment indices written as colour
  std::vector<uint32_t> inputs;  // attachment indices read as input attachments
  int depthStencil = -1;         // attachment index, -1 for none
  // Aspect read through each input (parallel to `inputs`; missing or 0: every aspect). A
  // depth-stencil attachment is read as one aspect, e.g. its stencil labels.
  std::vector<VkImageAspectFlags> inputAspects;
};

class RenderPass {
 public:
  RenderPass() = default;
  RenderPass(const Context& ctx, const std::vector<AttachmentDesc>& attachments, const std::vector<SubpassDesc>& subpasses);
  ~RenderPass() { reset(); }
  RenderPass(RenderPass&& o) noexcept { *this = std::move(o); }
  RenderPass& operator=(RenderPass&& o) noexcept;
  RenderPass(const RenderPass&) = delete;
  RenderPass& operator=(const RenderPass&) = delete;
  VkRenderPass handle() const { return pass_; }
  void reset();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkRenderPass pass_ = VK_NULL_HANDLE;
};

class Framebuffer {
 public:
  Framebuffer() = default;
  Framebuffer(const Context& ctx, const RenderPass& pass, const std::vector<VkImageView>& views, uint32_t width,
              uint32_t height);
  ~Framebuffer() { reset(); }
  Framebuffer(Framebuffer&& o) noexcept { *this = std::move(o); }
  Framebuffer& operator=(Framebuffer&& o) noexcept;
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;
  VkFramebuffer handle() const { return framebuffer_; }
  void reset();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
};

}  // namespace af::vk

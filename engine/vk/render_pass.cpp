#include "vk/render_pass.h"

#include <utility>

#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

namespace {
constexpr VkPipelineStageFlags kFragmentStages = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                                 VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT |
                                                 VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                                 VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
constexpr VkAccessFlags kAttachmentAccess =
    VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_INPUT_ATTACHMENT_READ_BIT;
}  // namespace

RenderPass::RenderPass(const Context& ctx, const std::vector<AttachmentDesc>& attachments,
                       const std::vector<SubpassDesc>& subpasses)
    : device_(ctx.device()) {
  std::vector<VkAttachmentDescription> descs;
  for (const AttachmentDesc& a : attachments) {
    VkAttachmentDescription d{};
    d.format = a.format;
    d.samples = VK_SAMPLE_COUNT_1_BIT;
    d.loadOp = a.load;
    d.storeOp = a.store;
    d.stencilLoadOp = a.stencilLoad;
    d.stencilStoreOp = a.stencilStore;
    d.initialLayout = a.initialLayout;
    d.finalLayout = a.finalLayout;
    descs.push_back(d);
  }
  // Reference arrays must outlive vkCreateRenderPass: keep them per subpass.
  std::vector<std::vector<VkAttachmentReference>> colorRefs(subpasses.size()), inputRefs(subpasses.size());
  std::vector<VkAttachmentReference> depthRefs(subpasses.size());
  std::vector<VkSubpassDescription> subs;
  std::vector<VkInputAttachmentAspectReference> aspectRefs;
  for (size_t s = 0; s < subpasses.size(); ++s) {
    const SubpassDesc& sd = subpasses[s];
    for (uint32_t c : sd.colors) colorRefs[s].push_back({c, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
    for (size_t k = 0; k < sd.inputs.size(); ++k) {
      const uint32_t i = sd.inputs[k];
      const bool ds = attachments[i].depthStencil;
      inputRefs[s].push_back({i, ds ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL : VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
      if (k < sd.inputAspects.size() && sd.inputAspects[k] != 0)
        aspectRefs.push_back({uint32_t(s), uint32_t(k), sd.inputAspects[k]});
    }
    VkSubpassDescription d{};
    d.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    d.colorAttachmentCount = uint32_t(colorRefs[s].size());
    d.pColorAttachments = colorRefs[s].data();
    d.inputAttachmentCount = uint32_t(inputRefs[s].size());
    d.pInputAttachments = inputRefs[s].data();
    if (sd.depthStencil >= 0) {
      depthRefs[s] = {uint32_t(sd.depthStencil), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
      d.pDepthStencilAttachment = &depthRefs[s];
    }
    subs.push_back(d);
  }
  std::vector<VkSubpassDependency> deps;
  // External -> first: earlier frames' writes (and transfers of cached attachments) complete.
  deps.push_back({VK_SUBPASS_EXTERNAL, 0, VK_PIPELINE_STAGE_TRANSFER_BIT | kFragmentStages, kFragmentStages,
                  VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT | kAttachmentAccess, kAttachmentAccess, 0});
  for (uint32_t s = 0; s + 1 < subpasses.size(); ++s)
    deps.push_back({s, s + 1, kFragmentStages, kFragmentStages, kAttachmentAccess, kAttachmentAccess,
                    VK_DEPENDENCY_BY_REGION_BIT});
  // Last -> external: results are copied out (readback or swapchain blit).
  deps.push_back({uint32_t(subpasses.size() - 1), VK_SUBPASS_EXTERNAL, kFragmentStages,
                  VK_PIPELINE_STAGE_TRANSFER_BIT | kFragmentStages, kAttachmentAccess,
                  VK_ACCESS_TRANSFER_READ_BIT | kAttachmentAccess, 0});
  VkRenderPassInputAttachmentAspectCreateInfo aspects{VK_STRUCTURE_TYPE_RENDER_PASS_INPUT_ATTACHMENT_ASPECT_CREATE_INFO};
  aspects.aspectReferenceCount = uint32_t(aspectRefs.size());
  aspects.pAspectReferences = aspectRefs.data();
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.pNext = aspectRefs.empty() ? nullptr : &aspects;
  info.attachmentCount = uint32_t(descs.size());
  info.pAttachments = descs.data();
  info.subpassCount = uint32_t(subs.size());
  info.pSubpasses = subs.data();
  info.dependencyCount = uint32_t(deps.size());
  info.pDependencies = deps.data();
  VK_CHECK(vkCreateRenderPass(device_, &info, nullptr, &pass_));
}

RenderPass& RenderPass::operator=(RenderPass&& o) noexcept {
  if (this != &o) {
    reset();
    device_ = std::exchange(o.device_, VK_NULL_HANDLE);
    pass_ = std::exchange(o.pass_, VK_NULL_HANDLE);
  }
  return *this;
}

void RenderPass::reset() {
  if (device_ && pass_) vkDestroyRenderPass(device_, pass_, nullptr);
  pass_ = VK_NULL_HANDLE;
  device_ = VK_NULL_HANDLE;
}

Framebuffer::Framebuffer(const Context& ctx, const RenderPass& pass, const std::vector<VkImageView>& views,
                         uint32_t width, uint32_t height)
    : device_(ctx.device()) {
  VkFramebufferCreateInfo info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  info.renderPass = pass.handle();
  info.attachmentCount = uint32_t(views.size());
  info.pAttachments = views.data();
  info.width = width;
  info.height = height;
  info.layers = 1;
  VK_CHECK(vkCreateFramebuffer(device_, &info, nullptr, &framebuffer_));
}

Framebuffer& Framebuffer::operator=(Framebuffer&& o) noexcept {
  if (this != &o) {
    reset();
    device_ = std::exchange(o.device_, VK_NULL_HANDLE);
    framebuffer_ = std::exchange(o.framebuffer_, VK_NULL_HANDLE);
  }
  return *this;
}

void Framebuffer::reset() {
  if (device_ && framebuffer_) vkDestroyFramebuffer(device_, framebuffer_, nullptr);
  framebuffer_ = VK_NULL_HANDLE;
  device_ = VK_NULL_HANDLE;
}

}  // namespace af::vk

#include "platform/imgui_layer.h"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <string>

#include "platform/window.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::platform {

namespace {
// The Vulkan backend reports its own calls' results here; a failure becomes the engine's typed
// error (the backend is C++, so it unwinds through it).
void checkBackendResult(VkResult r) {
  if (r != VK_SUCCESS) throw vk::VulkanError(r, "Dear ImGui's Vulkan backend", __FILE__, __LINE__);
}
}  // namespace

Result<std::unique_ptr<ImGuiLayer>> ImGuiLayer::create(Window& window) {
  std::unique_ptr<ImGuiLayer> layer(new ImGuiLayer());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini in the working folder: every start looks the same
  ImGui::StyleColorsDark();
  if (!ImGui_ImplGlfw_InitForVulkan(window.handle(), true))
    return makeError(ErrorCode::DeviceUnavailable, "Dear ImGui's GLFW backend did not start");
  layer->glfwReady_ = true;
  return layer;
}

Status ImGuiLayer::attachDevice(const vk::Context& ctx, const vk::Swapchain& swapchain) {
  if (vulkanReady_) detachDevice();
  ctx_ = &ctx;
  swapchain_ = &swapchain;
  try {
    pool_ = vk::DescriptorPool(ctx, 8, {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8}});
    vk::AttachmentDesc color{swapchain.format()};
    color.load = VK_ATTACHMENT_LOAD_OP_LOAD;  // over the views already in the image
    color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    pass_ = vk::RenderPass(ctx, {color}, {vk::SubpassDesc{{0}}});
    makeFramebuffers();

    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = ctx.instance();
    info.PhysicalDevice = ctx.physicalDevice();
    info.Device = ctx.device();
    info.QueueFamily = ctx.queueFamily();
    info.Queue = ctx.queue();
    info.DescriptorPool = pool_.handle();
    info.Subpass = 0;
    info.MinImageCount = swapchain.minImageCount();
    info.ImageCount = std::max(swapchain.imageCount(), swapchain.minImageCount());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkBackendResult;
    if (!ImGui_ImplVulkan_Init(&info, pass_.handle()))
      return makeError(ErrorCode::DeviceUnavailable, "Dear ImGui's Vulkan backend did not start");
    vulkanReady_ = true;
    vk::OneShot upload(ctx);
    ImGui_ImplVulkan_CreateFontsTexture(upload.cmd());
    upload.submitAndWait();
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("starting the panels failed: ") + e.what());
  }
  return {};
}

void ImGuiLayer::detachDevice() {
  if (frameOpen_) discardFrame();  // the frame whose composition failed: its panels go unseen
  if (vulkanReady_) ImGui_ImplVulkan_Shutdown();
  vulkanReady_ = false;
  framebuffers_.clear();
  pass_ = {};
  pool_ = {};
  ctx_ = nullptr;
  swapchain_ = nullptr;
}

ImGuiLayer::~ImGuiLayer() {
  // The caller has waited for the last frame that drew with the backend's buffers.
  if (vulkanReady_) ImGui_ImplVulkan_Shutdown();
  if (glfwReady_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiLayer::makeFramebuffers() {
  framebuffers_.clear();
  const VkExtent2D e = swapchain_->extent();
  for (uint32_t i = 0; i < swapchain_->imageCount(); ++i)
    framebuffers_.emplace_back(*ctx_, pass_, std::vector<VkImageView>{swapchain_->view(i)}, e.width, e.height);
  generation_ = swapchain_->generation();
}

void ImGuiLayer::newFrame() {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  frameOpen_ = true;
}

void ImGuiLayer::record(VkCommandBuffer cmd, const vk::SwapchainImage& image) {
  ImGui::Render();
  frameOpen_ = false;
  // A rebuilt swapchain has new views; the frames that used the old framebuffers have been
  // waited for (the swapchain waits for its queue before rebuilding).
  if (generation_ != swapchain_->generation()) makeFramebuffers();
  const VkExtent2D e = swapchain_->extent();
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = pass_.handle();
  begin.framebuffer = framebuffers_[image.index].handle();
  begin.renderArea = {{0, 0}, e};
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
  vkCmdEndRenderPass(cmd);
}

void ImGuiLayer::discardFrame() {
  ImGui::EndFrame();
  frameOpen_ = false;
}

bool ImGuiLayer::wantsMouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool ImGuiLayer::wantsKeyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

}  // namespace af::platform

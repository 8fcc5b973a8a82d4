// ImGuiLayer: Dear ImGui (Debian's libimgui-dev) on the viewer's window and swapchain, through
// the GLFW and Vulkan backends that ship with the package. Its draw is one render pass over the
// swapchain image that keeps what the frame already holds (the views blitted there), so the
// panels lie over the views without a second copy. ImGui's callbacks are installed after the
// window's own, and chain to them, so the window still gathers its drag, wheel and key input;
// wantsMouse() says when that input belongs to a panel instead.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>
#include <vector>

#include "core/result.h"
#include "vk/descriptor_pool.h"
#include "vk/render_pass.h"
#include "vk/swapchain.h"

namespace af::vk {
class Context;
}

namespace af::platform {

class Window;

class ImGuiLayer {
 public:
  // One layer per process (ImGui's backends keep global state). The font atlas is uploaded here.
  static Result<std::unique_ptr<ImGuiLayer>> create(Window& window, const vk::Context& ctx, const vk::Swapchain& swapchain);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Starts the frame's panels (ImGui::NewFrame): ImGui calls may follow until record().
  void newFrame();
  // Ends the frame's panels and records their draw into the image, which is in
  // COLOR_ATTACHMENT_OPTIMAL before and after (the caller's barriers move it there and on).
  void record(VkCommandBuffer cmd, const vk::SwapchainImage& image);
  // Ends the frame's panels without drawing them (no swapchain image this frame).
  void discardFrame();
  bool wantsMouse() const;
  bool wantsKeyboard() const;

 private:
  ImGuiLayer(const vk::Context& ctx, const vk::Swapchain& swapchain) : ctx_(&ctx), swapchain_(&swapchain) {}
  void makeFramebuffers();

  const vk::Context* ctx_;
  const vk::Swapchain* swapchain_;
  vk::DescriptorPool pool_;
  vk::RenderPass pass_;
  std::vector<vk::Framebuffer> framebuffers_;  // one per swapchain image
  uint64_t generation_ = 0;                    // the swapchain's, when they were made
  bool glfwReady_ = false, vulkanReady_ = false;
};

}  // namespace af::platform

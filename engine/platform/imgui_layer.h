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
  // One layer per process (ImGui's backends keep global state): ImGui's context and its GLFW
  // backend; the Vulkan backend comes with attachDevice().
  static Result<std::unique_ptr<ImGuiLayer>> create(Window& window);
  ~ImGuiLayer();
  // The window's device failed: the Vulkan backend lets go of it (its last frame waited for or
  // the device lost), while ImGui's context, the panels' state and the GLFW backend stay.
  // newFrame(), record() and discardFrame() need a device: attachDevice() starts the Vulkan
  // backend on it and uploads the font atlas there.
  void detachDevice();
  Status attachDevice(const vk::Context& ctx, const vk::Swapchain& swapchain);
  bool hasDevice() const { return vulkanReady_; }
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
  ImGuiLayer() = default;
  void makeFramebuffers();

  const vk::Context* ctx_ = nullptr;
  const vk::Swapchain* swapchain_ = nullptr;
  vk::DescriptorPool pool_;
  vk::RenderPass pass_;
  std::vector<vk::Framebuffer> framebuffers_;  // one per swapchain image
  uint64_t generation_ = 0;                    // the swapchain's, when they were made
  bool glfwReady_ = false, vulkanReady_ = false;
  bool frameOpen_ = false;  // newFrame() ran and neither record() nor discardFrame() since
};

}  // namespace af::platform

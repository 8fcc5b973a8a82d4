// Window: the GLFW window of the viewer, its Vulkan surface and its input, the only GLFW user.
// Creation fails with DeviceUnavailable (and GLFW's own words) when there is no display.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>
#include <string>
#include <vector>

#include "core/result.h"

struct GLFWwindow;

namespace af::platform {

// Input gathered since the last poll().
struct InputEvents {
  double dragX = 0.0, dragY = 0.0;  // pixels moved with the left button held
  double scroll = 0.0;              // wheel steps (positive: away from the user)
  bool dragging = false;            // the left button is down now
  bool resetView = false;           // R
  bool togglePause = false;         // space
};

class Window {
 public:
  // Initialises GLFW (once per process) and opens a fixed-size window without a client API.
  static Result<std::unique_ptr<Window>> create(const std::string& title, int width, int height);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  // Instance extensions the surface needs (valid after create()).
  static std::vector<const char*> requiredInstanceExtensions();
  // Creates the window's surface on `instance`. destroySurface() (also run by the destructor)
  // must run before the instance is destroyed.
  Result<VkSurfaceKHR> createSurface(VkInstance instance);
  void destroySurface();

  bool shouldClose() const;
  InputEvents poll();
  void setTitle(const std::string& title);
  // For the overlay glue of this module (platform/imgui_layer.h), which installs its callbacks.
  GLFWwindow* handle() const { return window_; }

 private:
  Window() = default;
  GLFWwindow* window_ = nullptr;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  InputEvents pending_;
  double lastX_ = 0.0, lastY_ = 0.0;
  bool haveCursor_ = false;
  friend struct WindowCallbacks;
};

}  // namespace af::platform

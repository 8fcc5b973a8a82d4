// Window: the GLFW window of the viewer, its Vulkan surface and its input, the only GLFW user.
// Creation fails with DeviceUnavailable (and GLFW's own words) when there is no display.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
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

  // Draws an RGB image (3 channels in [0, 1]) with its top left corner at window pixel (x, y) without any
  // Vulkan device: the viewer's way of showing the live image while its window's device is
  // gone (window_pixels.cpp, through X11). False when the window system is not X11 (GLFW on
  // Wayland) or its visual is not 24-bit true colour; nothing is drawn then. While a swapchain
  // presents to the window its images cover what this drew.
  bool showPixels(const Image& rgb, int x = 0, int y = 0);
  // What the window system holds for the window now (XGetImage), as RGB: a test's proof of what
  // showPixels drew. False (rgb untouched) where showPixels cannot draw.
  bool readShownPixels(Image& rgb) const;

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

#include "platform/window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <mutex>

namespace af::platform {

namespace {
std::string& lastGlfwError() {
  static std::string message;
  return message;
}
void onGlfwError(int code, const char* description) {
  lastGlfwError() = std::string(description ? description : "unknown") + " (GLFW error " + std::to_string(code) + ")";
}
bool initGlfw() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    glfwSetErrorCallback(onGlfwError);
    ok = glfwInit() == GLFW_TRUE;
  });
  return ok;
}
}  // namespace

struct WindowCallbacks {
  static Window& of(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }
  static void cursor(GLFWwindow* w, double x, double y) {
    Window& self = of(w);
    if (self.haveCursor_ && glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
      self.pending_.dragX += x - self.lastX_;
      self.pending_.dragY += y - self.lastY_;
    }
    self.lastX_ = x;
    self.lastY_ = y;
    self.haveCursor_ = true;
  }
  static void scroll(GLFWwindow* w, double, double dy) { of(w).pending_.scroll += dy; }
  static void key(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    Window& self = of(w);
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    if (key == GLFW_KEY_R) self.pending_.resetView = true;
    if (key == GLFW_KEY_SPACE) self.pending_.togglePause = true;
  }
};

Result<std::unique_ptr<Window>> Window::create(const std::string& title, int width, int height) {
  if (!initGlfw()) return makeError(ErrorCode::DeviceUnavailable, "no display for the viewer: " + lastGlfwError());
  if (!glfwVulkanSupported())
    return makeError(ErrorCode::DeviceUnavailable, "GLFW finds no Vulkan loader for windows: " + lastGlfwError());
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);  // one detector pixel per window pixel
  std::unique_ptr<Window> w(new Window());
  w->window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!w->window_) return makeError(ErrorCode::DeviceUnavailable, "cannot open a window: " + lastGlfwError());
  glfwSetWindowUserPointer(w->window_, w.get());
  glfwSetCursorPosCallback(w->window_, WindowCallbacks::cursor);
  glfwSetScrollCallback(w->window_, WindowCallbacks::scroll);
  glfwSetKeyCallback(w->window_, WindowCallbacks::key);
  return w;
}

Window::~Window() {
  destroySurface();
  if (window_) glfwDestroyWindow(window_);
}

void Window::destroySurface() {
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  surface_ = VK_NULL_HANDLE;
}

std::vector<const char*> Window::requiredInstanceExtensions() {
  uint32_t n = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&n);
  return names ? std::vector<const char*>(names, names + n) : std::vector<const char*>{};
}

Result<VkSurfaceKHR> Window::createSurface(VkInstance instance) {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  const VkResult r = glfwCreateWindowSurface(instance, window_, nullptr, &surface);
  if (r != VK_SUCCESS) return makeError(ErrorCode::DeviceUnavailable, "cannot create the window's Vulkan surface: " + lastGlfwError());
  instance_ = instance;
  surface_ = surface;
  return surface;
}

bool Window::shouldClose() const { return glfwWindowShouldClose(window_) == GLFW_TRUE; }

InputEvents Window::poll() {
  glfwPollEvents();
  InputEvents e = pending_;
  e.dragging = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  pending_ = {};
  return e;
}

void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

}  // namespace af::platform

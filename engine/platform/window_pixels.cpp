// Window::showPixels: the live image drawn into the viewer's window by the X server itself
// (XPutImage), for the time the window's Vulkan device is gone. GLFW gives the X11 display and
// window of its own window (glfw3native.h); Xlib is included here only, after every engine
// header, because it defines macros (Status, None, Bool) that clash with engine names.
#include "platform/window.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>

// GLFW's X11 native access (glfw3native.h with GLFW_EXPOSE_NATIVE_X11 declares these two, but
// also includes Xrandr's header for its monitor functions, a package this needs nothing from).
extern "C" {
Display* glfwGetX11Display(void);
::Window glfwGetX11Window(GLFWwindow* window);
}

namespace af::platform {

namespace {
// A channel in [0, 1] placed in a true-colour visual's mask.
struct ChannelPacking {
  explicit ChannelPacking(unsigned long mask)
      : shift(mask ? std::countr_zero(mask) : 0), maxValue(mask ? float(mask >> shift) : 0.0f) {}
  uint32_t operator()(float v) const { return uint32_t(std::clamp(v, 0.0f, 1.0f) * maxValue + 0.5f) << shift; }
  int shift;
  float maxValue;
};
}  // namespace

namespace {
struct TrueColourWindow {
  Display* display = nullptr;
  ::Window window = 0;
  XWindowAttributes attributes{};
};
// The X11 window behind a GLFW window, when it is a 24-bit true-colour one.
bool trueColourWindow(GLFWwindow* glfw, TrueColourWindow& out) {
  out.display = glfwGetX11Display();
  out.window = glfwGetX11Window(glfw);
  if (!out.display || !out.window) return false;
  if (!XGetWindowAttributes(out.display, out.window, &out.attributes) || !out.attributes.visual) return false;
  return out.attributes.visual->c_class == TrueColor && (out.attributes.depth == 24 || out.attributes.depth == 32);
}
float unpackChannel(unsigned long pixel, unsigned long mask) {
  if (mask == 0) return 0.0f;
  const int shift = std::countr_zero(mask);
  return float(double((pixel & mask) >> shift) / double(mask >> shift));
}
}  // namespace

bool Window::readShownPixels(Image& rgb) const {
  TrueColourWindow w;
  if (!trueColourWindow(window_, w)) return false;
  XImage* image = XGetImage(w.display, w.window, 0, 0, unsigned(w.attributes.width), unsigned(w.attributes.height),
                            AllPlanes, ZPixmap);
  if (!image) return false;
  const Visual* visual = w.attributes.visual;
  Image out(w.attributes.width, w.attributes.height, 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const unsigned long pixel = XGetPixel(image, x, y);
      out.at(x, y, 0) = unpackChannel(pixel, visual->red_mask);
      out.at(x, y, 1) = unpackChannel(pixel, visual->green_mask);
      out.at(x, y, 2) = unpackChannel(pixel, visual->blue_mask);
    }
  XDestroyImage(image);
  rgb = std::move(out);
  return true;
}

bool Window::showPixels(const Image& rgb, int x0, int y0) {
  if (rgb.channels != 3 || rgb.width <= 0 || rgb.height <= 0 || x0 < 0 || y0 < 0) return false;
  TrueColourWindow w;
  if (!trueColourWindow(window_, w)) return false;
  Display* display = w.display;
  const ::Window xwindow = w.window;
  const XWindowAttributes& attributes = w.attributes;
  const Visual* visual = attributes.visual;
  const int width = std::min(rgb.width, attributes.width - x0), height = std::min(rgb.height, attributes.height - y0);
  if (width <= 0 || height <= 0) return false;
  const ChannelPacking red(visual->red_mask), green(visual->green_mask), blue(visual->blue_mask);
  std::vector<uint32_t> pixels(size_t(width) * size_t(height));
  for (int y = 0; y < height; ++y) {
    const float* in = &rgb.pixels[size_t(y) * size_t(rgb.width) * 3];
    uint32_t* out = &pixels[size_t(y) * size_t(width)];
    for (int x = 0; x < width; ++x, in += 3) out[x] = red(in[0]) | green(in[1]) | blue(in[2]);
  }
  XImage* image = XCreateImage(display, attributes.visual, unsigned(attributes.depth), ZPixmap, 0,
                               reinterpret_cast<char*>(pixels.data()), unsigned(width), unsigned(height), 32, 0);
  if (!image) return false;
  image->byte_order = std::endian::native == std::endian::little ? LSBFirst : MSBFirst;  // our words, our order
  GC gc = XCreateGC(display, xwindow, 0, nullptr);
  XPutImage(display, xwindow, gc, image, 0, 0, x0, y0, unsigned(width), unsigned(height));
  XFreeGC(display, gc);
  image->data = nullptr;  // the pixels are the vector's, not Xlib's to free
  XDestroyImage(image);
  XFlush(display);
  return true;
}

}  // namespace af::platform

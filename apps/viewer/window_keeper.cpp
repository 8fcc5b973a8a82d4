#include "apps/viewer/window_keeper.h"

#include <cstdio>

#include "apps/session/gpu_stack.h"
#include "apps/session/thread_priority.h"
#include "apps/viewer/window_screen.h"
#include "vk/vk_check.h"

namespace af::app {

namespace {
// The last composed frame of a device, waited for; a lost device has nothing running any more.
void waitForLastFrame(WindowDevice& device) {
  try {
    device.composer().waitForPreviousFrame();
  } catch (const vk::VulkanError&) {
  }
}
}  // namespace

WindowKeeper::WindowKeeper(platform::Window& window, platform::ImGuiLayer& overlay, ViewerSession& fused,
                           std::unique_ptr<WindowDevice> device, const WindowDeviceRequest& request,
                           WindowRecovery::Options options)
    : window_(&window),
      overlay_(&overlay),
      fused_(&fused),
      start_(WindowRecovery::Clock::now()),
      device_(std::move(device)),
      recovery_(window, request, options, start_) {}

WindowKeeper::~WindowKeeper() {
  if (device_) waitForLastFrame(*device_);
  fused_->detachWindow();
  overlay_->detachDevice();
  device_.reset();
}

double WindowKeeper::nowMs() const {
  return std::chrono::duration<double, std::milli>(WindowRecovery::Clock::now() - start_).count();
}

void WindowKeeper::fail(const std::string& message, int frame, const std::vector<ViewCell>& cells) {
  std::fprintf(stderr, "angiofuse-viewer: the window's Vulkan device failed: %s; the live image goes on, drawn "
                       "without it, while a new device is built\n", message.c_str());
  const bool duringRecovery = health_.down();
  health_.failures.push_back({message, nowMs(), duringRecovery});
  if (!duringRecovery) health_.outages.push_back({frame, nowMs()});
  if (device_) waitForLastFrame(*device_);
  overlay_->detachDevice();
  fused_->detachWindow();
  backdropText_.clear();
  recovery_.start(std::move(device_), cells);
}

bool WindowKeeper::adoptIfReady(int frame, const std::vector<ViewCell>& cells) {
  if (device_) return false;
  std::unique_ptr<WindowDevice> rebuilt = recovery_.take();
  if (!rebuilt) return false;
  // The frame thread's priority for the driver threads the rebuild started at its lower one.
  matchThisThreadPriority(rebuilt->driverThreads());
  device_ = std::move(rebuilt);
  Status attached = device_->attachPanels(*overlay_);
  if (attached.ok()) try {
      fused_->attachWindow(device_->ctx());
    } catch (const vk::VulkanError& e) {
      attached = makeError(ErrorCode::DeviceLost, std::string("the fused cell on the new device: ") + e.what());
    }
  if (!attached.ok()) {
    fail(attached.error().message, frame, cells);
    return false;
  }
  health_.outages.back().upAtMs = nowMs();
  return true;
}

bool WindowKeeper::drawWithoutDevice(int windowWidth, int windowHeight, int panelX, const std::vector<ViewCell>& cells,
                                     bool fusedChanged, Image* readBack) {
  WindowHealth::Outage& outage = health_.outages.back();
  const std::string kind = liveFailureName(failureOfVulkanError(health_.failures.back().message));
  const std::string text = windowDownText(kind, recovery_.attempts());
  if (!fusedChanged && text == backdropText_ && !readBack) return true;  // the window shows it already
  bool shown = true;
  if (text != backdropText_) {
    shown = window_->showPixels(windowBackdrop(windowWidth, windowHeight, panelX, text));
    if (shown) backdropText_ = text;
  }
  for (const ViewCell& c : cells)
    if (const Image cell = fusedCell(c, fused_->lastFrame()); shown && !cell.pixels.empty())
      shown = window_->showPixels(cell, c.rect.x, c.rect.y);
  (shown ? outage.framesDrawnByCpu : outage.framesNotShown)++;
  if (shown && readBack && !window_->readShownPixels(*readBack)) *readBack = Image();
  return shown;
}

}  // namespace af::app

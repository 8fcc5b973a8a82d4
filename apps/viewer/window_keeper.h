// The window's device through its failures (window_device.h): which device composes now (none
// while a new one is being built), what happens when it fails (its last frame waited for or
// found lost, the panels and the fused cell let go of it, WindowRecovery builds the next), how a
// rebuilt one is taken over between frames, and how the live image is drawn meanwhile (the
// CPU-drawn backdrop with the banner once per outage, then the fused cell each frame). Whatever
// ends the viewer, the keeper goes before the panels and the fused view: it waits for the last
// composed frame before the device, its images and the panels' buffers go.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "apps/viewer/viewer_session.h"
#include "apps/viewer/window_device.h"

namespace af::app {

class WindowKeeper {
 public:
  WindowKeeper(platform::Window& window, platform::ImGuiLayer& overlay, ViewerSession& fused,
               std::unique_ptr<WindowDevice> device, const WindowDeviceRequest& request, WindowRecovery::Options options);
  ~WindowKeeper();
  WindowKeeper(const WindowKeeper&) = delete;
  WindowKeeper& operator=(const WindowKeeper&) = delete;

  // The device composing now; null during an outage.
  WindowDevice* device() const { return device_.get(); }
  // The device failed at `frame`: the recovery starts (views to prime in `cells`). The message
  // goes to stderr and to the health record.
  void fail(const std::string& message, int frame, const std::vector<ViewCell>& cells);
  // Between frames, during an outage: takes a rebuilt device when one is ready (true: the next
  // composed frame is the first on it). A failure to attach to it starts the recovery again.
  bool adoptIfReady(int frame, const std::vector<ViewCell>& cells);
  // During an outage: draws the fused view's last frame into its cell, over the backdrop, when
  // it is new (fusedChanged) or the backdrop's text changed; the window keeps it otherwise. False
  // when nothing could be drawn (no X11). With `readBack`, what the window shows afterwards.
  bool drawWithoutDevice(int windowWidth, int windowHeight, int panelX, const std::vector<ViewCell>& cells,
                         bool fusedChanged, Image* readBack);

  const WindowHealth& health() const { return health_; }
  const WindowRecovery& recovery() const { return recovery_; }

 private:
  double nowMs() const;

  platform::Window* window_;
  platform::ImGuiLayer* overlay_;
  ViewerSession* fused_;
  WindowRecovery::Clock::time_point start_;
  std::unique_ptr<WindowDevice> device_;
  WindowRecovery recovery_;  // after device_: its thread stops before this keeper's device goes
  WindowHealth health_;
  std::string backdropText_;  // what the drawn backdrop says ("" none drawn in this outage)
};

}  // namespace af::app

// The window's own Vulkan device and everything on it: the context, the window's surface and
// swapchain, the volume, MPR and angioscopy views (with their volume uploads), the
// patient-motion check, and the composer (once the panels are attached to the device). The
// fused view is not on it: its frames come from the live session's device (viewer_session.h)
// and only its cell's texture lives here (ViewerSession::attachWindow).
//
// When this device fails (lost, out of memory) the viewer keeps the live image: the frames go
// on being delivered and are drawn into the window without Vulkan (Window::showPixels) with a
// red banner, while WindowRecovery (below) destroys the failed device and builds a new one on
// a thread of its own, with back-off; the frame thread then attaches the panels and the fused
// cell to it and composes on it again.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "apps/session/motion_schedule.h"
#include "apps/viewer/angioscopy_view.h"
#include "apps/viewer/frame_composer.h"
#include "apps/viewer/fused_source.h"
#include "apps/viewer/view_layout.h"
#include "apps/viewer/volume_views.h"
#include "platform/imgui_layer.h"
#include "platform/window.h"
#include "vk/context.h"
#include "vk/swapchain.h"

namespace af::app {

struct WindowDeviceRequest {
  bool validation = false;
  int width = 0, height = 0;                 // the window's pixels
  const VolumeInputs* volume = nullptr;      // what the volume and angioscopy views show (outlives the device)
  const Volume* registeredVolume = nullptr;  // the motion check's (null: no check)
  double motionCheckPeriodS = 0.0;
  // A rebuild must bring back the views the first device had: their failure fails it (retried).
  bool volumesRequired = false, angioscopyRequired = false;
};

class WindowDevice {
 public:
  // The device, surface and swapchain must come up; then the views of request.volume (none
  // when null) and the motion check, as buildViews.
  static Result<std::unique_ptr<WindowDevice>> create(platform::Window& window, const WindowDeviceRequest& request);
  // The volume, MPR and angioscopy views (a view that cannot come up is left out, its *Missing
  // says why) and the motion check (which must come up) of the request. At start-up the viewer
  // builds the device first (the phantom source is simulated on it), then the views.
  Status buildViews(const WindowDeviceRequest& request);
  // The composer first (it waits for its last frame, or finds the device lost), the views,
  // the swapchain, the surface, then the device.
  ~WindowDevice();
  WindowDevice(const WindowDevice&) = delete;
  WindowDevice& operator=(const WindowDevice&) = delete;

  // The first frame of each view in these cells (their pipelines, empty-space grids and first
  // images), so that the frame that starts composing on a rebuilt device only blits them: done
  // by the recovery's thread, before the frame thread takes the device.
  Status primeViews(const std::vector<ViewCell>& cells);
  // On the frame thread: the panels' Vulkan backend on this device and the composer over them.
  Status attachPanels(platform::ImGuiLayer& overlay);

  vk::Context& ctx() const { return *ctx_; }
  FrameComposer& composer() const { return *composer_; }
  VolumeViews* volumes() const { return volumes_.get(); }
  AngioscopyView* angioscopy() const { return angioscopy_.get(); }
  MotionSchedule* motion() const { return motion_.get(); }
  const std::string& volumesMissing() const { return volumesMissing_; }
  const std::string& angioscopyMissing() const { return angioscopyMissing_; }
  // Threads the driver started while the device was built (thread_priority.h).
  const std::vector<int>& driverThreads() const { return driverThreads_; }

 private:
  explicit WindowDevice(platform::Window& window) : window_(&window) {}

  platform::Window* window_;
  std::unique_ptr<vk::Context> ctx_;  // first: destroyed last
  bool surface_ = false;              // the window holds the surface; this device destroys it
  std::unique_ptr<vk::Swapchain> swapchain_;
  std::unique_ptr<VolumeViews> volumes_;
  std::unique_ptr<AngioscopyView> angioscopy_;
  std::unique_ptr<MotionSchedule> motion_;
  std::unique_ptr<FrameComposer> composer_;  // last: destroyed first
  std::string volumesMissing_, angioscopyMissing_;
  std::vector<int> driverThreads_;
};

// One failure of the window's device, or of a rebuild of it.
struct WindowFailure {
  std::string message;
  double atMs = 0.0;  // since the viewer's clock started (the live log's)
  bool duringRecovery = false;
};

// What the window's device went through in a run (the summary's "window" object).
struct WindowHealth {
  std::vector<WindowFailure> failures;  // of the device in use (and of attaching a rebuilt one)
  struct Outage {
    int frame = 0;          // the frame whose composition failed
    double downAtMs = 0.0;  // the failure
    double upAtMs = -1.0;   // the first frame composed on the new device (-1: not yet)
    int framesDrawnByCpu = 0, framesNotShown = 0;
  };
  std::vector<Outage> outages;
  bool down() const { return !outages.empty() && outages.back().upAtMs < 0.0; }
};

// Destroys a failed window device and builds a new one on a thread of its own (below the frame
// thread's priority, as the live session's rebuilds), retrying with exponential back-off
// until one comes up or the viewer ends.
class WindowRecovery {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    double firstDelayMs = 50.0, factor = 2.0, maxDelayMs = 2000.0;
    int injectedFailures = 0;           // testing: the first rebuilds fail at their first Vulkan call
    VkResult injectedResult = VK_ERROR_DEVICE_LOST;
  };
  WindowRecovery(platform::Window& window, WindowDeviceRequest request, Options options, Clock::time_point epoch);
  ~WindowRecovery();  // stops retrying, lets the attempt in flight finish, joins
  WindowRecovery(const WindowRecovery&) = delete;
  WindowRecovery& operator=(const WindowRecovery&) = delete;

  // Starts a recovery from this failed device (refused while one runs); the new device's views
  // in these cells are primed (WindowDevice::primeViews).
  void start(std::unique_ptr<WindowDevice> failed, std::vector<ViewCell> cells);
  bool running() const { return running_; }
  // The new device, once, when a rebuild succeeded.
  std::unique_ptr<WindowDevice> take();
  // The failed rebuilds since the process started (WindowFailure::duringRecovery is true).
  std::vector<WindowFailure> failures() const;
  int attempts() const { return attempts_; }

 private:
  void run(std::unique_ptr<WindowDevice> failed, const std::vector<ViewCell>& cells);

  platform::Window* window_;
  WindowDeviceRequest request_;
  Options options_;
  Clock::time_point epoch_;
  mutable std::mutex mutex_;
  std::unique_ptr<WindowDevice> built_;
  std::vector<WindowFailure> failures_;
  std::atomic<bool> running_{false}, stop_{false};
  std::atomic<int> attempts_{0};
  int injectedLeft_;
  std::thread thread_;
};

}  // namespace af::app

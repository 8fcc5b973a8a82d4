#include "apps/viewer/window_device.h"

#include <algorithm>
#include <exception>

#include "apps/session/rebuild_worker.h"
#include "apps/session/thread_priority.h"
#include "vk/vk_check.h"

namespace af::app {

Result<std::unique_ptr<WindowDevice>> WindowDevice::create(platform::Window& window, const WindowDeviceRequest& rq) {
  std::unique_ptr<WindowDevice> d(new WindowDevice(window));
  const std::vector<int> threadsBefore = processThreadIds();
  vk::ContextOptions co;
  co.validation = rq.validation;
  co.instanceExtensions = platform::Window::requiredInstanceExtensions();
  co.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  AF_ASSIGN(d->ctx_, vk::Context::create(co));
  AF_ASSIGN(const VkSurfaceKHR surface, window.createSurface(d->ctx_->instance()));
  d->surface_ = true;
  AF_ASSIGN(d->swapchain_, vk::Swapchain::create(*d->ctx_, surface, uint32_t(rq.width), uint32_t(rq.height)));
  AF_TRY(d->buildViews(rq));
  d->driverThreads_ = threadsStartedBetween(threadsBefore, processThreadIds());
  return d;
}

Status WindowDevice::buildViews(const WindowDeviceRequest& rq) {
  if (rq.volume) {
    auto volumes = VolumeViews::create(*ctx_, *rq.volume);
    if (volumes.ok()) volumes_ = std::move(volumes).value();
    else volumesMissing_ = volumes.error().message;
    if (rq.volume->volume) {
      std::optional<geometry::PinholeParams> start;
      const auto& view = rq.volume->view;
      if (view && view->camera == scene::ViewCamera::Endoscope) start = view->endoscope;
      auto angio = AngioscopyView::create(*ctx_, *rq.volume->volume, start);
      if (angio.ok()) angioscopy_ = std::move(angio).value();
      else angioscopyMissing_ = angio.error().message;
    } else {
      angioscopyMissing_ = volumesMissing_;
    }
  }
  if (rq.volumesRequired && !volumes_) return makeError(ErrorCode::DeviceUnavailable, "the volume views: " + volumesMissing_);
  if (rq.angioscopyRequired && !angioscopy_)
    return makeError(ErrorCode::DeviceUnavailable, "the angioscopy view: " + angioscopyMissing_);
  if (rq.registeredVolume && rq.motionCheckPeriodS > 0.0) {
    AF_ASSIGN(motion_, MotionSchedule::create(*ctx_, *rq.registeredVolume, rq.motionCheckPeriodS, {}));
  }
  return {};
}

WindowDevice::~WindowDevice() {
  composer_.reset();
  motion_.reset();
  angioscopy_.reset();
  volumes_.reset();
  swapchain_.reset();
  if (surface_) window_->destroySurface();  // before the instance
}

Status WindowDevice::primeViews(const std::vector<ViewCell>& cells) {
  std::vector<ViewBlit> blits;
  for (const ViewCell& c : cells) {
    bool moving = false;
    Result<bool> drawn = true;
    const render::RenderTarget* target = nullptr;
    if (c.kind == ViewKind::Volume && volumes_) {
      drawn = volumes_->renderVolume({}, c.rect.width, c.rect.height, moving);
      target = volumes_->vrTarget();
    } else if (c.kind == ViewKind::Mpr && volumes_) {
      drawn = volumes_->renderMpr({}, c.rect.width, c.rect.height);
      target = volumes_->mprTarget();
    } else if (c.kind == ViewKind::Angioscopy && angioscopy_) {
      drawn = angioscopy_->render({}, 0.0, c.rect.width, c.rect.height, moving);
      target = angioscopy_->target();
    }
    if (!drawn.ok()) return drawn.error();
    blits.push_back(viewBlitOf(target, c.rect));
  }
  return FrameComposer::warmUp(*ctx_, swapchain_->format(), swapchain_->extent(), blits);
}

Status WindowDevice::attachPanels(platform::ImGuiLayer& overlay) {
  AF_TRY(overlay.attachDevice(*ctx_, *swapchain_));
  try {
    composer_ = std::make_unique<FrameComposer>(*ctx_, *swapchain_, overlay);
  } catch (const vk::VulkanError& e) {
    overlay.detachDevice();
    return makeError(ErrorCode::DeviceLost, std::string("starting the window's composer failed: ") + e.what());
  }
  return {};
}

WindowRecovery::WindowRecovery(platform::Window& window, WindowDeviceRequest request, Options options,
                               Clock::time_point epoch)
    : window_(&window), request_(request), options_(options), epoch_(epoch), injectedLeft_(options.injectedFailures) {}

WindowRecovery::~WindowRecovery() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void WindowRecovery::start(std::unique_ptr<WindowDevice> failed, std::vector<ViewCell> cells) {
  if (running_) return;
  if (thread_.joinable()) thread_.join();  // the previous recovery's thread, finished
  running_ = true;
  thread_ = std::thread([this, dead = std::move(failed), cells = std::move(cells)]() mutable { run(std::move(dead), cells); });
}

std::unique_ptr<WindowDevice> WindowRecovery::take() {
  std::lock_guard lock(mutex_);
  return std::move(built_);
}

std::vector<WindowFailure> WindowRecovery::failures() const {
  std::lock_guard lock(mutex_);
  return failures_;
}

void WindowRecovery::run(std::unique_ptr<WindowDevice> failed, const std::vector<ViewCell>& cells) {
  // Below the frame thread, which keeps delivering and drawing the live frames meanwhile; the
  // driver threads of the new device inherit this and get the frame thread's priority back
  // when it takes the device (viewer_loop.cpp).
  lowerThisThreadPriority(RebuildWorker::kRebuildNice);
  failed.reset();  // its memory is what the new device may need
  double delayMs = options_.firstDelayMs;
  while (!stop_) {
    ++attempts_;
    if (injectedLeft_ > 0) {
      --injectedLeft_;
      vk::injectFaultOnThisThreadAfter(1, options_.injectedResult);
    }
    Result<std::unique_ptr<WindowDevice>> built = makeError(ErrorCode::DeviceUnavailable, "not built");
    try {
      built = WindowDevice::create(*window_, request_);
      if (built.ok())
        if (Status primed = built.value()->primeViews(cells); !primed.ok()) built = primed.error();
    } catch (const std::exception& e) {  // a Vulkan call outside a Result path, or a bug: retried as well
      built = makeError(ErrorCode::DeviceLost, std::string("rebuilding the window's device failed: ") + e.what());
    }
    vk::injectFaultOnThisThreadAfter(0, VK_SUCCESS);
    if (built.ok()) {
      std::lock_guard lock(mutex_);
      built_ = std::move(built).value();
      running_ = false;  // with the device in place: take() then start() finds the recovery over
      return;
    }
    {
      std::lock_guard lock(mutex_);
      failures_.push_back({built.error().message,
                           std::chrono::duration<double, std::milli>(Clock::now() - epoch_).count(), true});
    }
    // Back off, waking often enough to stop at once when the viewer ends.
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(delayMs));
    while (!stop_ && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    delayMs = std::min(delayMs * options_.factor, options_.maxDelayMs);
  }
  running_ = false;
}

}  // namespace af::app

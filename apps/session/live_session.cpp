#include "apps/session/live_session.h"

#include <malloc.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <utility>
#include <thread>

#include "apps/session/frame_helpers.h"
#include "apps/session/rebuild_worker.h"
#include "apps/session/status_banner.h"
#include "apps/session/thread_priority.h"
#include "core/image_resample.h"
#include "core/log.h"

namespace af::app {

namespace {
bool sameSlab(const render::Slab& a, const render::Slab& b) {
  return a.centerMm == b.centerMm && a.normal == b.normal && a.thicknessMm == b.thicknessMm;
}

std::string upper(std::string s) {
  for (char& c : s) c = c == '_' ? ' ' : char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

LiveSession::LiveSession(LiveSessionOptions options, std::unique_ptr<LayerSource> layers, const LiveInput& start)
    : options_(std::move(options)),
      machine_(options_.retry),
      worker_(std::make_unique<RebuildWorker>(std::move(layers), options_.rebuildHook)) {
  machine_.requestRebuild(LiveClock::now());
  poll(start);
}

LiveSession::~LiveSession() = default;

void LiveSession::keepFrameMemoryMapped() {
  // 32 MiB is the largest threshold glibc accepts on 64-bit (it refuses more and keeps 128 KiB).
  if (mallopt(M_MMAP_THRESHOLD, 32 << 20) != 1 || mallopt(M_TRIM_THRESHOLD, 512 << 20) != 1)
    logWarn("live session: could not keep large allocations in mapped memory (mallopt refused)");
}

StackRequest LiveSession::requestFor(const LiveInput& in) const {
  StackRequest rq;
  rq.context = options_.context;
  rq.width = options_.width;
  rq.height = options_.height;
  rq.movingFactor = options_.movingFactor;
  rq.movingSamplesPerVoxel = options_.movingSamplesPerVoxel;
  rq.blend = blendOf(in);
  rq.calibration = options_.calibration;
  rq.meshShown = meshShown_;
  rq.slabShown = slabShown_;
  rq.rgba8Full = options_.rgba8Frames;
  rq.rgba8Reduced = options_.rgba8Frames && options_.movingAtReducedSize;
  rq.pose = in.pose;
  rq.slab = in.slab;
  rq.fluoro = in.fluoro ? *in.fluoro : Image(options_.width, options_.height);
  rq.attempt = machine_.attemptsSinceFull() + 1;
  return rq;
}

void LiveSession::poll(const LiveInput& current) {
  const auto now = LiveClock::now();
  if (auto build = worker_->takeResult()) adopt(std::move(*build));
  if (machine_.attemptDue(now) && !worker_->busy()) {
    if (worker_->start(requestFor(current), freshLayers_)) {
      freshLayers_ = false;
      machine_.onAttemptStarted();
      ++rebuildsStarted_;
    }
  }
}

void LiveSession::adopt(StackBuild build) {
  const auto now = LiveClock::now();
  if (!build.stack) {  // no usable device this time: keep whatever still draws live frames
    machine_.onAttemptFailed(build.failure, build.message, now);
    return;
  }
  worker_->destroyLater(std::move(stack_));
  stack_ = std::move(build.stack);
  deviceName_ = stack_->ctx->deviceName();
  // The live frames run on this device's driver threads now: the frame thread's priority.
  if (!matchThisThreadPriority(stack_->driverThreads) && !priorityWarned_) {
    priorityWarned_ = true;
    logWarn("live session: the rebuilt device's driver threads keep the rebuild's lower CPU priority "
            "(raising it needs CAP_SYS_NICE)");
  }
  resetFilter_ = true;
  if (std::exchange(reloadAfterBuild_, false)) {
    // Built from the layers (or selection) before a reload: their device serves live frames, the
    // new layers follow (freshLayers_ still says whether they are read again).
    releaseLayers();
    machine_.onAttemptSucceeded();
    machine_.requestRebuild(now);
  } else if (stack_->hasLayers()) {
    machine_.onAttemptSucceeded();
  } else {
    machine_.onAttemptFailed(build.failure, build.message, now);
    if (build.failure == LiveFailure::MeshLoad || build.failure == LiveFailure::VolumeLoad) freshLayers_ = true;
  }
}

void LiveSession::onStackFailure(const std::string& message, bool deviceUsable) {
  const LiveFailure kind = failureOfVulkanError(message);
  machine_.onFailure(kind, message, LiveClock::now());
  resetFilter_ = true;
  if (!deviceUsable || kind == LiveFailure::DeviceLost) {
    // A lost device is never touched again: its teardown goes to the rebuild thread.
    worker_->destroyLater(std::move(stack_));
    return;
  }
  // Memory or a pipeline: free the layers' memory and go on without them.
  releaseLayers();
}

void LiveSession::releaseLayers() {
  if (!stack_ || !stack_->hasLayers()) return;
  // While the GPU live-only renderer draws the live frames it shares the layers' queue and
  // command pool, so they go here, on this thread. Otherwise the frames go to the CPU path,
  // which leaves this device alone until the stack is replaced, and the rebuild thread frees
  // them: at seed size on lavapipe that took about 33 ms, a frame period, inside the frame that
  // failed (docs/RELIABILITY.md). The worker destroys in order: they go before their stack does.
  if (gpuLiveOnlyPreferred()) stack_->dropLayers();
  else worker_->destroyLater(stack_->takeLayers());
}

bool LiveSession::renderFused(const LiveInput& in, LiveFrame& out) {
  if (!stack_ || !stack_->hasLayers() || machine_.state() != LiveState::Full) return false;
  Result<render::FusionFrame> f = makeError(ErrorCode::InvalidArgument, "no frame");
  int width = options_.width, height = options_.height;
  if (in.moving && options_.movingAtReducedSize) {
    width /= options_.movingFactor;
    height /= options_.movingFactor;
    const Image small = downsampleBox(*in.fluoro, options_.movingFactor);
    f = stack_->reduced->render(geometryFor(in.pose, options_.movingFactor, options_.calibration), &small, blendOf(in),
                                true, true);
    stack_->layerClipFromWorld = Mat4(0.0);
  } else if (in.moving) {
    f = renderReduced(*stack_->reduced, in.pose, options_.movingFactor, *in.fluoro, blendOf(in), options_.width,
                      options_.height, options_.calibration);
    stack_->layerClipFromWorld = Mat4(0.0);  // the full renderer's cached layer is of another pose now
  } else {
    const geometry::CarmGeometry g = geometryFor(in.pose, 1, options_.calibration);
    bool dirty = g.clipFromWorld != stack_->layerClipFromWorld || !sameSlab(in.slab, stack_->layerSlab);
    if (stack_->slabShown && !sameSlab(in.slab, stack_->layerSlab)) {
      for (render::FusionRenderer* r : {stack_->full.get(), stack_->reduced.get()})
        if (auto st = r->updateSoftTissue(in.slab, stack_->layers->transferFunction); !st.ok()) {
          onStackFailure(st.error().message, true);
          return false;
        }
      dirty = true;
    }
    stack_->layerSlab = in.slab;
    f = stack_->full->render(g, in.fluoro, blendOf(in), dirty, resetFilter_);
    if (f.ok()) stack_->layerClipFromWorld = g.clipFromWorld;
  }
  if (!f.ok()) {
    onStackFailure(f.error().message, true);
    return false;
  }
  if (!f.value().rgba8.empty()) {
    out.rgba8 = std::move(f.value().rgba8);
    out.rgba8Width = width;
    out.rgba8Height = height;
  } else {
    out.rgb = std::move(f.value().rgb);
  }
  return true;
}

bool LiveSession::gpuLiveOnlyPreferred() const {
  if (options_.liveOnly != LiveOnlyPath::Auto) return options_.liveOnly == LiveOnlyPath::Gpu;
  return stack_ && !stack_->ctx->isCpuDevice();
}

bool LiveSession::renderGpuFluoroOnly(const LiveInput& in, Image& rgb) {
  if (!stack_ || !stack_->fluoroOnly) return false;
  auto f = stack_->fluoroOnly->render(geometryFor(in.pose, 1, options_.calibration), in.fluoro, blendOf(in), false,
                                      resetFilter_);
  if (!f.ok()) {
    onStackFailure(f.error().message, false);
    return false;
  }
  rgb = std::move(f.value().rgb);
  return true;
}

LiveFrame LiveSession::deliver(const LiveInput& in) {
  if (!in.fluoro || in.fluoro->width != options_.width || in.fluoro->height != options_.height || in.fluoro->channels != 1)
    throw std::invalid_argument("live session: the fluoroscopy frame must be " + std::to_string(options_.width) + " x " +
                                std::to_string(options_.height) + " pixels, 1 channel");
  poll(in);
  LiveFrame out;
  LivePath path = LivePath::Fused;
  if (!renderFused(in, out)) {
    path = LivePath::GpuFluoroOnly;
    if (lastPath_ != path) resetFilter_ = true;
    if (!gpuLiveOnlyPreferred() || !renderGpuFluoroOnly(in, out.rgb)) {
      path = LivePath::CpuFluoroOnly;
      if (lastPath_ != path) cpu_.reset();
      out.rgb = cpu_.render(*in.fluoro, blendOf(in));
    }
  }
  if (path != LivePath::CpuFluoroOnly) resetFilter_ = false;
  lastPath_ = path;
  out.status = status();
  out.status.path = path;
  out.status.text = path == LivePath::Fused ? "" : statusText(path);
  if (options_.registrationUnconfirmed && path == LivePath::Fused) {
    if (out.rgba8.empty()) markUnconfirmedRegistration(out.rgb);
    else markUnconfirmedRegistration(out.rgba8, out.rgba8Width, out.rgba8Height);
  }
  if (path != LivePath::Fused)
    drawStatusBanner(out.rgb, out.status.text, path == LivePath::CpuFluoroOnly ? kBannerRed : kBannerAmber);
  return out;
}

std::string LiveSession::statusText(LivePath path) const {
  std::string text = path == LivePath::CpuFluoroOnly ? "LIVE ONLY (CPU)" : "LIVE ONLY (GPU)";
  const LiveFailure f = machine_.reason();
  text += f == LiveFailure::None ? " - LOADING 3D LAYERS" : " - 3D OFF: " + upper(liveFailureName(f));
  if (machine_.state() == LiveState::Recovering) text += " - RECOVERING (TRY " + std::to_string(machine_.attemptsSinceFull()) + ")";
  else if (machine_.state() == LiveState::Degraded) text += " - RETRY SOON";
  return text;
}

LiveStatus LiveSession::status() const {
  LiveStatus s;
  s.state = machine_.state();
  s.path = lastPath_;
  s.failure = machine_.reason();
  s.attempt = machine_.attemptsSinceFull();
  return s;
}

void LiveSession::reloadLayers(const LiveInput& current) {
  freshLayers_ = true;
  rebuildLayers(current);
}

void LiveSession::showLayers(bool mesh, bool slab, const LiveInput& current) {
  if (mesh == meshShown_ && slab == slabShown_) return;
  meshShown_ = mesh;
  slabShown_ = slab;
  rebuildLayers(current);
}

void LiveSession::rebuildLayers(const LiveInput& current) {
  releaseLayers();
  if (machine_.state() == LiveState::Recovering) reloadAfterBuild_ = true;
  machine_.requestRebuild(LiveClock::now());
  poll(current);
}

bool LiveSession::waitUntilFull(const LiveInput& current, double timeoutMs) {
  const auto end = LiveClock::now() + std::chrono::duration_cast<LiveClock::duration>(std::chrono::duration<double, std::milli>(timeoutMs));
  for (;;) {
    poll(current);
    if (machine_.state() == LiveState::Full) return true;
    if (LiveClock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

Result<Image> LiveSession::renderCheckFrame(const LiveInput& in) {
  if (!stack_ || !stack_->hasLayers() || machine_.state() != LiveState::Full)
    return makeError(ErrorCode::InvalidArgument, "the 3-D layers are not shown (session " +
                                                     std::string(liveStateName(machine_.state())) + ")");
  AF_ASSIGN(render::FusionFrame f, stack_->full->render(geometryFor(in.pose, 1, options_.calibration), in.fluoro,
                                                        blendOf(in), true, true));
  resetFilter_ = true;
  if (f.rgb.pixels.empty() && !f.rgba8.empty()) return imageOfRgba8(f.rgba8, options_.width, options_.height);
  return std::move(f.rgb);
}

}  // namespace af::app

// The live session: the one object a program showing the fused view calls once per live
// fluoroscopy frame (deliver). It owns the GPU stack (Vulkan context and renderers), the CPU
// fallback and the rebuild thread, and guarantees a frame for every call whatever fails:
//
//   fused view          -> the 3-D layers fail (mesh or volume load, shader build, memory)
//   GPU live-only view  -> the device fails (lost, or the live-only renderer fails as well)
//   CPU live-only view  (core/fluoro_reference processing, no device at all)
//
// A failed frame is redone at once on the next path down, inside the same call, so the caller
// never sees a missing frame. Recovery (a new device, renderers, layers) runs on the rebuild
// thread with exponential back-off (live_state.h) and is swapped in between two frames. Every
// frame says what it shows and why (LiveStatus), and every frame that is not the fused view
// carries the status banner (status_banner.h); an unconfirmed registration keeps its stripe.
#pragma once

#include <memory>
#include <vector>

#include "apps/session/cpu_fluoro_path.h"
#include "apps/session/gpu_stack.h"
#include "apps/session/layer_source.h"
#include "apps/session/live_state.h"

namespace af::app {

class RebuildWorker;

// Which path draws the live-only view while the device is usable. On a CPU device (lavapipe)
// the GPU live-only renderer is the same cores doing the same filter through the driver's
// thread hand-offs and a render pass: at 512 x 512 here it took 8-14 ms a frame (p95 29 ms)
// against 1.6 ms (p95 2.8 ms) for the CPU path (docs/RELIABILITY.md), so Auto takes the CPU
// path there and the GPU renderer on a real GPU.
enum class LiveOnlyPath { Auto, Gpu, Cpu };

struct LiveSessionOptions {
  int width = 512, height = 512;  // detector pixels of every frame
  int movingFactor = 2;           // resolution divisor of moving frames
  // Moving frames stay at 1/movingFactor of the detector instead of being brought back to its
  // grid on the CPU (a window scales them in its blit for nothing; the viewer).
  bool movingAtReducedSize = false;
  // Fused frames come as the renderer's RGBA8 bytes (LiveFrame::rgba8), not converted to floats
  // (moving ones too with movingAtReducedSize): for a window that uploads them as they are.
  bool rgba8Frames = false;
  double movingSamplesPerVoxel = 1.0;
  FluoroBlendSettings blend;      // unless a frame brings its own (LiveInput::blend)
  const geometry::CalibrationTable* calibration = nullptr;  // null: the ideal geometry; outlives the session
  vk::ContextOptions context;     // every rebuilt device uses these
  bool registrationUnconfirmed = false;
  LiveOnlyPath liveOnly = LiveOnlyPath::Auto;
  RetryPolicy retry;
  RebuildHook rebuildHook;        // testing: arms injected faults inside rebuilds (rebuild thread)
};

// One live frame's input: the C-arm pose and slab now, the frame from the fluoroscopy feed,
// and whether something is moving (moving frames use the reduced renderer and preview mesh).
struct LiveInput {
  geometry::CarmPose pose;
  render::Slab slab;
  const Image* fluoro = nullptr;
  bool moving = false;
  const FluoroBlendSettings* blend = nullptr;  // null: the session's (LiveSessionOptions::blend)
};

struct LiveStatus {
  LiveState state = LiveState::Degraded;
  LivePath path = LivePath::CpuFluoroOnly;
  LiveFailure failure = LiveFailure::None;  // the latest failure while not Full
  std::string text;                         // the banner's words ("" in the fused view)
  int attempt = 0;                          // rebuild attempts since the layers were last shown
};

struct LiveFrame {
  Image rgb;  // 3 channels, width x height (a moving fused frame: 1/movingFactor of it with
              // movingAtReducedSize), banner and registration stripe drawn in
  // With rgba8Frames, a fused frame as RGBA8 bytes (rows top down) instead, rgb then empty.
  std::vector<uint8_t> rgba8;
  int rgba8Width = 0, rgba8Height = 0;
  LiveStatus status;
};

class LiveSession {
 public:
  // Starts the first build at once; frames delivered before it is ready are CPU live-only frames.
  LiveSession(LiveSessionOptions options, std::unique_ptr<LayerSource> layers, const LiveInput& start);
  ~LiveSession();
  // Once per process, before the first frame (a program showing live frames calls it): large
  // allocations (the per-frame 1-3 MB images) stay in memory glibc already mapped instead of
  // being mapped and unmapped each frame, whose fresh pages fault under the address-space lock
  // that the rebuild thread holds while it maps a driver, LLVM code or a volume. Measured at
  // 512 x 512 here: live-only frames of up to 74 ms at the start of a rebuild without it, at
  // most 25 ms with it (docs/RELIABILITY.md).
  static void keepFrameMemoryMapped();

  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  // The frame for this input: always one, on the best path available now.
  LiveFrame deliver(const LiveInput& input);
  // The layer data changed (a new mesh, volume or registration): the current layers stop being
  // shown at once and are loaded and built again in the background.
  void reloadLayers(const LiveInput& current);
  // Which of the loaded layers are drawn (a viewer's layer switches). A change stops the layers
  // being shown at once and builds them again from the loaded data (no reload) in the background.
  void showLayers(bool mesh, bool slab, const LiveInput& current);
  // Between frames: adopts a finished rebuild and starts a due one (deliver does this too).
  void poll(const LiveInput& current);
  // Polls until the fused view is back or the time is up (start-up and tests; not per frame).
  bool waitUntilFull(const LiveInput& current, double timeoutMs);
  // Testing: the fused frame for `input` with the filter restarted and the layers re-rendered,
  // without banner, on the current stack (an error when the layers are not shown).
  Result<Image> renderCheckFrame(const LiveInput& input);

  LiveStatus status() const;
  const std::vector<LiveFailureRecord>& failures() const { return machine_.failures(); }
  int rebuildsStarted() const { return rebuildsStarted_; }
  const std::string& deviceName() const { return deviceName_; }

 private:
  StackRequest requestFor(const LiveInput& input) const;
  void adopt(StackBuild build);
  void onStackFailure(const std::string& message, bool deviceUsable);
  void releaseLayers();  // the layers stop being shown; their memory is freed off this frame when it can be
  void rebuildLayers(const LiveInput& current);
  const FluoroBlendSettings& blendOf(const LiveInput& input) const { return input.blend ? *input.blend : options_.blend; }
  bool renderFused(const LiveInput& input, LiveFrame& out);
  bool renderGpuFluoroOnly(const LiveInput& input, Image& rgb);
  bool gpuLiveOnlyPreferred() const;
  std::string statusText(LivePath path) const;

  LiveSessionOptions options_;
  LiveStateMachine machine_;
  std::unique_ptr<GpuStack> stack_;
  CpuFluoroPath cpu_;
  LivePath lastPath_ = LivePath::CpuFluoroOnly;
  bool resetFilter_ = true;     // the next frame restarts the temporal filter (a path change)
  bool freshLayers_ = true;     // the next rebuild loads the layers again
  bool reloadAfterBuild_ = false;  // a reload came while a build of the old layers ran
  bool meshShown_ = true, slabShown_ = true;
  int rebuildsStarted_ = 0;
  bool priorityWarned_ = false;
  std::string deviceName_;
  std::unique_ptr<RebuildWorker> worker_;  // last: its thread stops before the stack goes
};

}  // namespace af::app

// One device's worth of the live session: a Vulkan context, the fluoroscopy-only renderer that
// keeps the live image when the 3-D layers are gone, and the two layer renderers (full
// resolution for still frames, reduced for moving ones). The live session builds a whole new
// stack on its rebuild thread (a new VkDevice, so nothing is shared with the stack the frame
// thread still draws with: no queue or command pool needs a lock) and swaps it in when ready.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apps/session/layer_source.h"
#include "apps/session/live_state.h"
#include "geometry/carm_pose.h"
#include "render/fusion_renderer.h"
#include "vk/context.h"

namespace af::app {

struct GpuStack {
  // Declared first, destroyed last: every renderer below is gone before its device.
  std::unique_ptr<vk::Context> ctx;
  std::unique_ptr<render::FusionRenderer> fluoroOnly;
  std::unique_ptr<render::FusionRenderer> full, reduced;
  std::shared_ptr<const SessionLayers> layers;
  // What the full renderer's cached layer shows: a frame of another C-arm geometry or slab
  // re-renders the layers.
  Mat4 layerClipFromWorld{0.0};
  render::Slab layerSlab;
  bool slabShown = false;  // the layer renderers hold a slab (updateSoftTissue applies)
  // Threads the driver started while this stack was built (thread_priority.h).
  std::vector<int> driverThreads;

  bool hasLayers() const { return full && reduced; }
  void dropLayers();
  // The layer renderers alone, moved out into a stack without a device of its own (theirs stays
  // in this one, which must outlive them): for destruction on another thread (RebuildWorker).
  std::unique_ptr<GpuStack> takeLayers();
};

// Where in a rebuild an injected fault (the testing hook) is armed: before the device and its
// fluoroscopy-only renderer, or before the layers are loaded and their renderers built.
enum class RebuildStage { Device, Layers };
using RebuildHook = std::function<void(int attempt, RebuildStage stage)>;

struct StackRequest {
  vk::ContextOptions context;
  int width = 512, height = 512;
  int movingFactor = 2;
  double movingSamplesPerVoxel = 1.0;
  FluoroBlendSettings blend;
  const geometry::CalibrationTable* calibration = nullptr;  // outlives the session
  bool meshShown = true, slabShown = true;  // the layer selection (LiveSession::showLayers)
  bool rgba8Full = false, rgba8Reduced = false;  // the layer renderers read back RGBA8 bytes
  geometry::CarmPose pose;  // the layers are rendered once at this pose, so the first frame is cheap
  render::Slab slab;
  Image fluoro;             // the frame they are rendered with (its output is discarded)
  int attempt = 1;
};

struct StackBuild {
  std::unique_ptr<GpuStack> stack;  // null: no usable device; else at least the fluoroscopy-only renderer
  LiveFailure failure = LiveFailure::None;  // why the stack has no layers (or is null)
  std::string message;
};

// The failure a Vulkan error message stands for (the VkResult it names; Other when none).
LiveFailure failureOfVulkanError(const std::string& message);

// Builds a stack: the device and the fluoroscopy-only renderer first (failing there gives a
// null stack), then the layers, from `cached` when set, else from `source` (a loaded set is
// returned in `loaded` so later rebuilds skip the load), then their renderers, rendered once.
StackBuild buildGpuStack(const StackRequest& request, LayerSource& source, std::shared_ptr<const SessionLayers> cached,
                         std::shared_ptr<const SessionLayers>& loaded, const RebuildHook& hook);

}  // namespace af::app

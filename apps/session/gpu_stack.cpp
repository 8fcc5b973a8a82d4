#include "apps/session/gpu_stack.h"

#include "apps/session/frame_helpers.h"
#include "apps/session/thread_priority.h"
#include "vk/vk_check.h"

namespace af::app {

void GpuStack::dropLayers() {
  full.reset();
  reduced.reset();
}

LiveFailure failureOfVulkanError(const std::string& message) {
  switch (vk::resultNamedIn(message)) {
    case VK_ERROR_DEVICE_LOST: return LiveFailure::DeviceLost;
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return LiveFailure::OutOfDeviceMemory;
    case VK_ERROR_OUT_OF_HOST_MEMORY: return LiveFailure::OutOfHostMemory;
    case VK_ERROR_INVALID_SHADER_NV: return LiveFailure::ShaderBuild;
    default: return LiveFailure::Other;
  }
}

namespace {

StackBuild failed(std::unique_ptr<GpuStack> stack, LiveFailure kind, std::string message) {
  if (stack) stack->dropLayers();
  return {std::move(stack), kind, std::move(message)};
}

StackBuild failedVulkan(std::unique_ptr<GpuStack> stack, const std::string& what, const std::string& message) {
  return failed(std::move(stack), failureOfVulkanError(message), what + ": " + message);
}

}  // namespace

StackBuild buildGpuStack(const StackRequest& rq, LayerSource& source, std::shared_ptr<const SessionLayers> cached,
                         std::shared_ptr<const SessionLayers>& loaded, const RebuildHook& hook) {
  if (hook) hook(rq.attempt, RebuildStage::Device);
  auto stack = std::make_unique<GpuStack>();
  const std::vector<int> threadsBefore = processThreadIds();
  auto ctx = vk::Context::create(rq.context);
  if (!ctx.ok()) return failedVulkan(nullptr, "creating the Vulkan device failed", ctx.error().message);
  stack->ctx = std::move(ctx).value();
  const geometry::CarmGeometry still = geometryFor(rq.pose, 1);
  {
    auto r = render::FusionRenderer::create(*stack->ctx, rq.width, rq.height);
    if (!r.ok()) return failedVulkan(nullptr, "the fluoroscopy-only renderer", r.error().message);
    // One frame now, so that the first live frame on this device costs what every frame does.
    if (auto f = r.value()->render(still, &rq.fluoro, rq.blend, true, true); !f.ok())
      return failedVulkan(nullptr, "the fluoroscopy-only renderer", f.error().message);
    stack->fluoroOnly = std::move(r).value();
  }
  stack->driverThreads = threadsStartedBetween(threadsBefore, processThreadIds());

  if (hook) hook(rq.attempt, RebuildStage::Layers);
  if (!cached) {
    LayerLoad l = source.load();
    if (!l.layers) return failed(std::move(stack), l.failure, l.message);
    cached = l.layers;
    loaded = cached;
  }
  stack->layers = cached;
  const SessionLayers& data = *cached;
  auto make = [&](int factor) {
    return makeLayerRenderer(*stack->ctx, data.mesh, data.previewMesh, data.softTissue(rq.slab), rq.width, rq.height,
                             factor, rq.movingSamplesPerVoxel);
  };
  auto full = make(1);
  if (!full.ok()) return failedVulkan(std::move(stack), "the 3-D layers", full.error().message);
  auto reduced = make(rq.movingFactor);
  if (!reduced.ok()) return failedVulkan(std::move(stack), "the 3-D layers", reduced.error().message);
  if (auto f = full.value()->render(still, &rq.fluoro, rq.blend, true, true); !f.ok())
    return failedVulkan(std::move(stack), "the 3-D layers", f.error().message);
  stack->full = std::move(full).value();
  stack->reduced = std::move(reduced).value();
  stack->layerClipFromWorld = still.clipFromWorld;
  stack->layerSlab = rq.slab;
  return {std::move(stack), LiveFailure::None, ""};
}

}  // namespace af::app

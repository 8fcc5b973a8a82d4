#include "apps/session/gpu_stack.h"

#include "apps/session/frame_helpers.h"
#include "apps/session/thread_priority.h"
#include "vk/vk_check.h"

namespace af::app {

void GpuStack::dropLayers() {
  full.reset();
  reduced.reset();
}

std::unique_ptr<GpuStack> GpuStack::takeLayers() {
  auto layersOnly = std::make_unique<GpuStack>();
  layersOnly->full = std::move(full);
  layersOnly->reduced = std::move(reduced);
  return layersOnly;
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

// A renderer of the layers that are there and selected, at 1/factor of the detector: the full
// mesh and the layer's own sampling for factor 1, else the preview mesh and preview sampling.
Result<std::unique_ptr<render::FusionRenderer>> makeStackRenderer(const vk::Context& ctx, const SessionLayers& data,
                                                                  const StackRequest& rq, int factor) {
  AF_ASSIGN(auto r, render::FusionRenderer::create(ctx, rq.width / factor, rq.height / factor));
  r->setReadBackRgba8(factor == 1 ? rq.rgba8Full : rq.rgba8Reduced);
  if (rq.meshShown && data.hasMesh())
    AF_TRY(r->setMesh(factor == 1 ? &data.mesh : &data.previewMesh, data.meshRgb, data.meshAmbient));
  if (rq.slabShown && data.hasSlab()) {
    render::SoftTissueLayer layer = data.softTissue(rq.slab);
    if (factor != 1) layer.samplesPerVoxel = rq.movingSamplesPerVoxel;
    AF_TRY(r->setSoftTissue(&layer));
  }
  return r;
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
  const geometry::CarmGeometry still = geometryFor(rq.pose, 1, rq.calibration);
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
  auto make = [&](int factor) { return makeStackRenderer(*stack->ctx, data, rq, factor); };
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
  stack->slabShown = rq.slabShown && data.hasSlab();
  return {std::move(stack), LiveFailure::None, ""};
}

}  // namespace af::app

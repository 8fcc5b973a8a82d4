#include "apps/session/live_faults.h"

#include "core/read_faults.h"
#include "vk/vk_check.h"

namespace af::app {

namespace {
constexpr InjectedFault kAll[] = {InjectedFault::DeviceLost, InjectedFault::OutOfDeviceMemory,
                                  InjectedFault::OutOfHostMemory, InjectedFault::ShaderBuild,
                                  InjectedFault::MeshLoad, InjectedFault::VolumeLoad};

VkResult vulkanResultOf(InjectedFault f) {
  switch (f) {
    case InjectedFault::DeviceLost: return VK_ERROR_DEVICE_LOST;
    case InjectedFault::OutOfDeviceMemory: return VK_ERROR_OUT_OF_DEVICE_MEMORY;
    case InjectedFault::OutOfHostMemory: return VK_ERROR_OUT_OF_HOST_MEMORY;
    default: return VK_SUCCESS;
  }
}

bool isLayerFault(InjectedFault f) { return vulkanResultOf(f) == VK_SUCCESS; }

// The layer source reads the mesh (one read), the preview mesh (one read), then the volume.
constexpr int kFirstVolumeRead = 3;
// The layers' second pipeline is the mesh's (the first is their renderer's blend pipeline).
constexpr int kMeshPipeline = 2;
}  // namespace

Result<InjectedFault> injectedFaultNamed(const std::string& name) {
  for (InjectedFault f : kAll)
    if (name == liveFailureName(failureOf(f))) return f;
  return makeError(ErrorCode::InvalidArgument, "unknown fault '" + name + "'");
}

LiveFailure failureOf(InjectedFault f) {
  switch (f) {
    case InjectedFault::DeviceLost: return LiveFailure::DeviceLost;
    case InjectedFault::OutOfDeviceMemory: return LiveFailure::OutOfDeviceMemory;
    case InjectedFault::OutOfHostMemory: return LiveFailure::OutOfHostMemory;
    case InjectedFault::ShaderBuild: return LiveFailure::ShaderBuild;
    case InjectedFault::MeshLoad: return LiveFailure::MeshLoad;
    case InjectedFault::VolumeLoad: return LiveFailure::VolumeLoad;
  }
  return LiveFailure::Other;
}

void LiveFaultInjector::inject(InjectedFault f, LiveSession& session, const LiveInput& current) {
  fault_ = int(f);
  if (isLayerFault(f)) {
    rebuildFailuresLeft_ = 1 + recoveryFaults;  // the reload's own rebuild, then the retries
    session.reloadLayers(current);
  } else {
    rebuildFailuresLeft_ = recoveryFaults;
    vk::injectFaultOnThisThreadAfter(vulkanCallsAfter, vulkanResultOf(f));
  }
}

RebuildHook LiveFaultInjector::hook() {
  return [this](int, RebuildStage stage) { onRebuild(stage); };
}

void LiveFaultInjector::onRebuild(RebuildStage stage) {
  const int current = fault_.load();
  if (current < 0) return;
  const auto f = InjectedFault(current);
  if ((stage == RebuildStage::Layers) != isLayerFault(f)) return;
  if (rebuildFailuresLeft_.fetch_sub(1) <= 0) {
    rebuildFailuresLeft_ = 0;
    return;
  }
  switch (f) {
    case InjectedFault::MeshLoad: injectReadFaultAfter(1); break;
    case InjectedFault::VolumeLoad: injectReadFaultAfter(kFirstVolumeRead); break;
    case InjectedFault::ShaderBuild: vk::injectShaderBuildFaultOnThisThreadAfter(kMeshPipeline); break;
    default: vk::injectFaultOnThisThreadAfter(1, vulkanResultOf(f)); break;
  }
}

}  // namespace af::app

// Testing only: the faults the live session must survive, injected into a running session
// (the trace tool's --inject-fault). Each kind enters where it would happen for real:
//   device_lost, out_of_device_memory, out_of_host_memory
//       the N-th Vulkan call of the frame thread from now fails (vk::injectFaultOnThisThreadAfter),
//       i.e. inside the next frame's render
//   shader_build, mesh_load, volume_load
//       the session reloads its layers (LiveSession::reloadLayers, as after a new mesh, volume or
//       registration) and the rebuild's mesh pipeline fails to build (VK_ERROR_INVALID_SHADER_NV),
//       or its read of the mesh or volume file fails with EIO (core/read_faults.h)
// and, for recoveryFaults > 0, the first rebuild attempts after it fail as well (the Vulkan kinds
// at the new device's first call, the layer kinds as above), so the back-off is exercised.
#pragma once

#include <atomic>
#include <string>

#include "apps/session/live_session.h"

namespace af::app {

enum class InjectedFault { DeviceLost, OutOfDeviceMemory, OutOfHostMemory, ShaderBuild, MeshLoad, VolumeLoad };

// From the option value (the names of liveFailureName); an InvalidArgument error otherwise.
Result<InjectedFault> injectedFaultNamed(const std::string& name);
LiveFailure failureOf(InjectedFault fault);

class LiveFaultInjector {
 public:
  int vulkanCallsAfter = 1;  // which Vulkan call of the frame thread fails (Vulkan kinds)
  int recoveryFaults = 0;    // rebuild attempts after the fault that fail too

  // Makes the fault happen now (call on the frame thread, right before deliver()).
  void inject(InjectedFault fault, LiveSession& session, const LiveInput& current);
  // For LiveSessionOptions::rebuildHook: runs on the rebuild thread.
  RebuildHook hook();

 private:
  void onRebuild(RebuildStage stage);
  std::atomic<int> fault_{-1};           // the InjectedFault being injected, -1 none
  std::atomic<int> rebuildFailuresLeft_{0};
};

}  // namespace af::app

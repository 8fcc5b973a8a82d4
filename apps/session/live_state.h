// The live session's state machine (no Vulkan here, so it is unit-tested on its own): what the
// session shows, why, and when it tries to bring the 3-D layers back.
//
//   Full        the fused view: live frames with the vessel mesh and the slab
//   Degraded    live frames only (the GPU fluoroscopy-only renderer, or the CPU path when no
//               device is usable), a rebuild scheduled after a back-off delay
//   Recovering  the same live frames while a rebuild (device, renderers, layers) runs in the
//               background; it ends in Full, or in Degraded with a longer back-off
//
// Every failure is kept with its time and message for the report and the on-frame banner. The
// back-off doubles after each failed attempt up to a cap and never gives up: a lost device
// may come back (a driver reset) and the live image is never blocked waiting for it.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace af::app {

using LiveClock = std::chrono::steady_clock;

enum class LiveState { Full, Degraded, Recovering };
// How the live frame was produced.
enum class LivePath { Fused, GpuFluoroOnly, CpuFluoroOnly };
// What failed. Device loss, memory and shader build failures come from Vulkan, the two load
// failures from the layer source.
enum class LiveFailure { None, DeviceLost, OutOfDeviceMemory, OutOfHostMemory, ShaderBuild, MeshLoad, VolumeLoad, Other };

const char* liveStateName(LiveState s);
const char* livePathName(LivePath p);
const char* liveFailureName(LiveFailure f);

struct RetryPolicy {
  double firstDelayMs = 50.0;  // after the first failure
  double factor = 2.0;         // each further failed attempt
  double maxDelayMs = 2000.0;
};

struct LiveFailureRecord {
  LiveFailure kind = LiveFailure::None;
  std::string message;
  LiveClock::time_point at;
  bool duringRecovery = false;  // a rebuild attempt failed (as opposed to the running stack)
};

class LiveStateMachine {
 public:
  explicit LiveStateMachine(RetryPolicy policy = {});

  LiveState state() const { return state_; }
  // Why the layers are not shown: the latest failure since the fused view was last shown (None
  // in Full, and while the layers load after a start or reload).
  LiveFailure reason() const { return reason_; }
  const std::vector<LiveFailureRecord>& failures() const { return failures_; }
  int attemptsSinceFull() const { return attempts_; }  // rebuilds started since the last Full state
  double currentDelayMs() const { return delayMs_; }

  // The running stack failed: Degraded, first attempt after the policy's first delay.
  void onFailure(LiveFailure kind, const std::string& message, LiveClock::time_point now);
  // The layers are wanted again from scratch (start-up, a reload): Degraded, attempt due now.
  void requestRebuild(LiveClock::time_point now);
  // True when Degraded and the back-off has passed: the caller starts a rebuild (Recovering).
  bool attemptDue(LiveClock::time_point now) const;
  void onAttemptStarted();
  // The rebuild gave a whole stack (Full) or failed, entirely or in its layers (Degraded, the
  // delay multiplied).
  void onAttemptSucceeded();
  void onAttemptFailed(LiveFailure kind, const std::string& message, LiveClock::time_point now);

 private:
  RetryPolicy policy_;
  LiveState state_ = LiveState::Full;
  std::vector<LiveFailureRecord> failures_;
  LiveClock::time_point nextAttempt_{};
  double delayMs_ = 0.0;
  int attempts_ = 0;
  LiveFailure reason_ = LiveFailure::None;
};

}  // namespace af::app

#include "apps/session/live_state.h"

#include <algorithm>

namespace af::app {

const char* liveStateName(LiveState s) {
  switch (s) {
    case LiveState::Full: return "full";
    case LiveState::Degraded: return "degraded";
    case LiveState::Recovering: return "recovering";
  }
  return "?";
}

const char* livePathName(LivePath p) {
  switch (p) {
    case LivePath::Fused: return "fused";
    case LivePath::GpuFluoroOnly: return "gpu_fluoro_only";
    case LivePath::CpuFluoroOnly: return "cpu_fluoro_only";
  }
  return "?";
}

const char* liveFailureName(LiveFailure f) {
  switch (f) {
    case LiveFailure::None: return "none";
    case LiveFailure::DeviceLost: return "device_lost";
    case LiveFailure::OutOfDeviceMemory: return "out_of_device_memory";
    case LiveFailure::OutOfHostMemory: return "out_of_host_memory";
    case LiveFailure::ShaderBuild: return "shader_build";
    case LiveFailure::MeshLoad: return "mesh_load";
    case LiveFailure::VolumeLoad: return "volume_load";
    case LiveFailure::Other: return "other";
  }
  return "?";
}

LiveStateMachine::LiveStateMachine(RetryPolicy policy) : policy_(policy) {}

void LiveStateMachine::onFailure(LiveFailure kind, const std::string& message, LiveClock::time_point now) {
  failures_.push_back({kind, message, now, false});
  reason_ = kind;
  // A failure while a rebuild runs changes nothing about that rebuild: its result decides.
  if (state_ == LiveState::Recovering) return;
  state_ = LiveState::Degraded;
  delayMs_ = policy_.firstDelayMs;
  nextAttempt_ = now + std::chrono::duration_cast<LiveClock::duration>(std::chrono::duration<double, std::milli>(delayMs_));
}

void LiveStateMachine::requestRebuild(LiveClock::time_point now) {
  if (state_ == LiveState::Recovering) return;
  state_ = LiveState::Degraded;
  attempts_ = 0;
  delayMs_ = 0.0;
  reason_ = LiveFailure::None;
  nextAttempt_ = now;
}

bool LiveStateMachine::attemptDue(LiveClock::time_point now) const {
  return state_ == LiveState::Degraded && now >= nextAttempt_;
}

void LiveStateMachine::onAttemptStarted() {
  state_ = LiveState::Recovering;
  ++attempts_;
}

void LiveStateMachine::onAttemptSucceeded() {
  state_ = LiveState::Full;
  attempts_ = 0;
  delayMs_ = 0.0;
  reason_ = LiveFailure::None;
}

void LiveStateMachine::onAttemptFailed(LiveFailure kind, const std::string& message, LiveClock::time_point now) {
  failures_.push_back({kind, message, now, true});
  reason_ = kind;
  state_ = LiveState::Degraded;
  delayMs_ = delayMs_ <= 0.0 ? policy_.firstDelayMs : std::min(policy_.maxDelayMs, delayMs_ * policy_.factor);
  nextAttempt_ = now + std::chrono::duration_cast<LiveClock::duration>(std::chrono::duration<double, std::milli>(delayMs_));
}

}  // namespace af::app

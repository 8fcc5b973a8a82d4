// Testing: the faults a viewer run injects (--inject-fault and friends, main.cpp). Two places:
//  - the fused view's live session (--inject-fault KIND[,KIND...], as the trace tool's live run:
//    apps/session/live_faults.h), one after the other, the first at --inject-fault-frame, each
//    next one --frames-per-fault frames later once the previous one has recovered; the session
//    keeps delivering live frames through each and brings its layers back;
//  - the window's own device (--inject-window-fault KIND, at --inject-fault-frame): the next
//    Vulkan call of the frame that composes the window fails. The viewer keeps delivering the
//    live frames and draws them without Vulkan while it builds a new window device (the first
//    --recovery-faults rebuilds failing too), then composes on that (window_device.h).
// For the layer faults the layers are files (written at set-up, under --fault-out or a
// temporary folder), so that a load failure is a real failed read.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/session/live_faults.h"
#include "apps/viewer/fused_source.h"
#include "apps/viewer/live_log.h"

namespace af::app {

class ViewerSession;

struct ViewerFaultOptions {
  std::vector<std::string> session;  // fault kinds into the live session, in order
  int vulkanCallsAfter = 1;          // which Vulkan call of the faulted frame fails
  int recoveryFaults = 0;
  int firstFrame = 15, framesPerFault = 45;
  std::string window;                // a Vulkan fault kind into the window's device ("" none)
  std::string outDir;                // screenshots and layer files ("": layer files in a temporary folder)
};

class ViewerFaults {
 public:
  // Refuses unknown kinds and layer faults the inputs have no layer for.
  static Result<std::unique_ptr<ViewerFaults>> create(ViewerFaultOptions options, const FusedInputs& inputs);
  ~ViewerFaults();

  bool sessionFaults() const { return !faults_.empty(); }
  LiveFaultInjector& injector() { return injector_; }
  // The layers from files when a layer fault is asked for (null: the session keeps them in memory).
  Result<std::unique_ptr<LayerSource>> layerSource(const FusedInputs& inputs);

  // Before frame `frame` is stepped: arms the next session fault when it is due and the fused
  // view is back from the previous one.
  void beforeFrame(int frame, ViewerSession& fused, ViewerLiveLog& log);
  // Before the window's frame is composed: arms the window fault at its frame.
  void beforePresent(int frame);
  bool windowFaultArmed() const { return windowArmed_; }
  bool windowFault() const { return windowResult_.has_value(); }
  VkResult windowResult() const { return windowResult_.value_or(VK_SUCCESS); }
  // Every session fault injected and the fused view back from the last.
  bool done(const ViewerSession& fused) const;
  int injected() const { return int(next_); }
  const ViewerFaultOptions& options() const { return o_; }

 private:
  ViewerFaultOptions o_;
  std::vector<InjectedFault> faults_;
  std::optional<VkResult> windowResult_;
  LiveFaultInjector injector_;
  size_t next_ = 0;
  bool windowArmed_ = false;
  std::string layerDir_;
  bool removeLayerDir_ = false;
};

}  // namespace af::app

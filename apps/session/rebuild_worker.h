// The live session's background thread: builds GPU stacks (gpu_stack.h) and destroys the ones
// the session is done with, so that neither a device's creation (instance, device, pipeline
// JIT, volume upload) nor its teardown ever runs on the frame thread. One build at a time; the
// layers it loaded are kept for the next builds until reloadLayers() asks for a fresh load.
#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "apps/session/gpu_stack.h"

namespace af::app {

class RebuildWorker {
 public:
  static constexpr int kRebuildNice = 10;  // CFS weight about 1/10 of the frame thread's

  RebuildWorker(std::unique_ptr<LayerSource> source, RebuildHook hook);
  ~RebuildWorker();  // lets the build in flight finish, destroys what it holds, joins
  RebuildWorker(const RebuildWorker&) = delete;
  RebuildWorker& operator=(const RebuildWorker&) = delete;

  // Starts a build (refused while one runs: returns false). freshLayers: load them again.
  bool start(StackRequest request, bool freshLayers);
  bool busy() const;
  // The finished build, once.
  std::optional<StackBuild> takeResult();
  // Hands a stack over for destruction on this thread.
  void destroyLater(std::unique_ptr<GpuStack> stack);

 private:
  void run();

  std::unique_ptr<LayerSource> source_;
  RebuildHook hook_;
  std::shared_ptr<const SessionLayers> cached_;  // touched by the worker thread only
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<StackRequest> request_;
  bool freshLayers_ = false;
  bool building_ = false;
  std::optional<StackBuild> result_;
  std::deque<std::unique_ptr<GpuStack>> graveyard_;
  bool stop_ = false;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace af::app

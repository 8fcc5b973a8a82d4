#include "apps/session/rebuild_worker.h"

#include <exception>

#include "apps/session/thread_priority.h"

namespace af::app {

RebuildWorker::RebuildWorker(std::unique_ptr<LayerSource> source, RebuildHook hook)
    : source_(std::move(source)), hook_(std::move(hook)), thread_([this] { run(); }) {}

RebuildWorker::~RebuildWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool RebuildWorker::start(StackRequest request, bool freshLayers) {
  {
    std::lock_guard lock(mutex_);
    if (building_ || request_ || result_) return false;
    request_ = std::move(request);
    freshLayers_ = freshLayers;
  }
  wake_.notify_all();
  return true;
}

bool RebuildWorker::busy() const {
  std::lock_guard lock(mutex_);
  return building_ || request_.has_value() || result_.has_value();
}

std::optional<StackBuild> RebuildWorker::takeResult() {
  std::lock_guard lock(mutex_);
  return std::exchange(result_, std::nullopt);
}

void RebuildWorker::destroyLater(std::unique_ptr<GpuStack> stack) {
  if (!stack) return;
  {
    std::lock_guard lock(mutex_);
    graveyard_.push_back(std::move(stack));
  }
  wake_.notify_all();
}

void RebuildWorker::run() {
  // Below the frame thread, and so are the driver threads a build starts (thread_priority.h).
  lowerThisThreadPriority(kRebuildNice);
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || request_ || !graveyard_.empty(); });
    // Old stacks first: their memory is what a build after an out-of-memory failure needs.
    while (!graveyard_.empty()) {
      std::unique_ptr<GpuStack> dead = std::move(graveyard_.front());
      graveyard_.pop_front();
      lock.unlock();
      dead.reset();
      lock.lock();
    }
    if (stop_) return;
    if (!request_) continue;
    StackRequest rq = std::move(*request_);
    request_.reset();
    if (std::exchange(freshLayers_, false)) cached_.reset();
    building_ = true;
    lock.unlock();
    StackBuild build;
    try {
      std::shared_ptr<const SessionLayers> loaded;
      build = buildGpuStack(rq, *source_, cached_, loaded, hook_);
      if (loaded) cached_ = loaded;
    } catch (const std::exception& e) {  // a bug, not an expected failure: still never the frame thread's problem
      build = {nullptr, LiveFailure::Other, std::string("rebuild failed: ") + e.what()};
    }
    lock.lock();
    building_ = false;
    result_ = std::move(build);
  }
}

}  // namespace af::app

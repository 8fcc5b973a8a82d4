// FrameContext: the per-frame owner of a command buffer, its fence and a deletion queue
// (EXAMPLES.md 4, Granite's per-frame destroy lists). Objects the recorded commands use but
// the caller wants to drop (a render target being resized, last frame's staging buffer) are
// handed to retire() and destroyed only once this frame's fence has signalled, at the next
// begin() or wait(). Nothing is kept alive by an idle wait on the device.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>
#include <utility>
#include <vector>

namespace af::vk {

class Context;

class FrameContext {
 public:
  FrameContext() = default;
  explicit FrameContext(const Context& ctx);
  ~FrameContext() { reset(); }
  FrameContext(FrameContext&& o) noexcept { *this = std::move(o); }
  FrameContext& operator=(FrameContext&& o) noexcept;
  FrameContext(const FrameContext&) = delete;
  FrameContext& operator=(const FrameContext&) = delete;

  // Waits for the previous submission (if any), destroys what it retired, starts recording.
  VkCommandBuffer begin();
  // Ends recording and submits with the frame's fence; returns without waiting. A swapchain
  // frame also waits for its image's acquisition and signals its present semaphore.
  void submit(const VkSemaphoreSubmitInfo* wait = nullptr, const VkSemaphoreSubmitInfo* signal = nullptr);
  // Waits for the submission and destroys what was retired before it. No-op when idle.
  void wait();
  bool pending() const { return pending_; }

  // Keeps `object` alive until the GPU has finished the commands recorded so far.
  template <typename T>
  void retire(T&& object) {
    retired_.push_back(std::make_shared<std::decay_t<T>>(std::forward<T>(object)));
  }
  size_t retiredCount() const { return retired_.size(); }

  void reset();

 private:
  const Context* ctx_ = nullptr;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  bool pending_ = false;    // submitted and not yet waited on
  bool recording_ = false;  // begun and not yet submitted
  std::vector<std::shared_ptr<void>> retired_;
};

}  // namespace af::vk

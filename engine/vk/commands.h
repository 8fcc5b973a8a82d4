// Command recording helpers: one-shot submissions, synchronization2 barriers, staging uploads
// and timestamp queries.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <vector>

#include "vk/buffer.h"
#include "vk/frame_context.h"
#include "vk/image.h"

namespace af::vk {

class Context;

// One primary command buffer and fence kept for a renderer's frames: begin() waits for nothing
// (the previous submission was waited on), resets both and starts recording; submitAndWait()
// submits and waits on the fence. Saves the allocation of a buffer and a fence per frame. The
// synchronous use of a FrameContext (vk/frame_context.h), which owns the buffer and fence.
class ReusableCommands {
 public:
  ReusableCommands() = default;
  explicit ReusableCommands(const Context& ctx) : frame_(ctx) {}
  VkCommandBuffer begin() { return frame_.begin(); }
  void submitAndWait() {
    frame_.submit();
    frame_.wait();
  }
  void reset() { frame_.reset(); }

 private:
  FrameContext frame_;
};

// Records into a fresh primary command buffer; submitAndWait() submits it with a fence and
// waits on that fence (not on the device), then the command buffer is freed.
class OneShot {
 public:
  explicit OneShot(const Context& ctx) : commands_(ctx), cmd_(commands_.begin()) {}
  VkCommandBuffer cmd() const { return cmd_; }
  void submitAndWait() { commands_.submitAndWait(); }

 private:
  ReusableCommands commands_;
  VkCommandBuffer cmd_;
};

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout oldLayout,
                  VkImageLayout newLayout, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// Copies bytes into a 2-D/3-D image through a staging buffer and leaves it in finalLayout,
// visible to reads by dstStage. Synchronous: volumes are uploaded once, not per frame.
void uploadImage(const Context& ctx, const Image& image, const void* data, size_t bytes,
                 VkImageLayout finalLayout, VkPipelineStageFlags2 dstStage);

// A device-local buffer holding `bytes` copied through a staging buffer (synchronous).
Buffer uploadBuffer(const Context& ctx, const void* data, size_t bytes, VkBufferUsageFlags usage);

// Timestamps around GPU work; values in milliseconds using the device's timestampPeriod.
class TimestampQueries {
 public:
  TimestampQueries() = default;
  TimestampQueries(const Context& ctx, uint32_t count);
  ~TimestampQueries() { reset(); }
  TimestampQueries(TimestampQueries&& o) noexcept { *this = std::move(o); }
  TimestampQueries& operator=(TimestampQueries&& o) noexcept;
  void resetQueries(VkCommandBuffer cmd);
  void write(VkCommandBuffer cmd, uint32_t index, VkPipelineStageFlags2 stage);
  // Milliseconds between two written queries (waits for their results).
  double millisecondsBetween(uint32_t first, uint32_t second) const;
  // Reads every query once (waiting), then elapsed() answers from those values.
  void fetchAll();
  double elapsedMs(uint32_t first, uint32_t second) const;
  void reset();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t count_ = 0;
  double periodNs_ = 1.0;
  std::vector<uint64_t> values_;
};

}  // namespace af::vk

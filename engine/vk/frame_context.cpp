#include "vk/frame_context.h"

#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

FrameContext::FrameContext(const Context& ctx) : ctx_(&ctx) {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = ctx.commandPool();
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &cmd_));
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  try {
    VK_CHECK(vkCreateFence(ctx.device(), &fenceInfo, nullptr, &fence_));
  } catch (...) {
    reset();
    throw;
  }
}

FrameContext& FrameContext::operator=(FrameContext&& o) noexcept {
  if (this != &o) {
    reset();
    ctx_ = std::exchange(o.ctx_, nullptr);
    cmd_ = std::exchange(o.cmd_, VK_NULL_HANDLE);
    fence_ = std::exchange(o.fence_, VK_NULL_HANDLE);
    pending_ = std::exchange(o.pending_, false);
    recording_ = std::exchange(o.recording_, false);
    retired_ = std::move(o.retired_);
  }
  return *this;
}

VkCommandBuffer FrameContext::begin() {
  wait();
  VK_CHECK(vkResetFences(ctx_->device(), 1, &fence_));
  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &info));
  recording_ = true;
  return cmd_;
}

void FrameContext::submit(const VkSemaphoreSubmitInfo* wait, const VkSemaphoreSubmitInfo* signal) {
  VK_CHECK(vkEndCommandBuffer(cmd_));
  recording_ = false;
  VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cmdInfo.commandBuffer = cmd_;
  VkSubmitInfo2 submitInfo{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submitInfo.commandBufferInfoCount = 1;
  submitInfo.pCommandBufferInfos = &cmdInfo;
  submitInfo.waitSemaphoreInfoCount = wait ? 1 : 0;
  submitInfo.pWaitSemaphoreInfos = wait;
  submitInfo.signalSemaphoreInfoCount = signal ? 1 : 0;
  submitInfo.pSignalSemaphoreInfos = signal;
  VK_CHECK(vkQueueSubmit2(ctx_->queue(), 1, &submitInfo, fence_));
  pending_ = true;
}

void FrameContext::wait() {
  if (pending_) {
    VK_CHECK(vkWaitForFences(ctx_->device(), 1, &fence_, VK_TRUE, UINT64_MAX));
    pending_ = false;
  }
  // Objects retired while recording a frame that was never submitted were never used by the
  // GPU either, so they may go now too.
  if (!recording_) retired_.clear();
}

void FrameContext::reset() {
  if (!ctx_) return;
  if (pending_) vkWaitForFences(ctx_->device(), 1, &fence_, VK_TRUE, UINT64_MAX);  // after a loss it returns at once
  pending_ = false;
  recording_ = false;
  retired_.clear();
  if (fence_) vkDestroyFence(ctx_->device(), fence_, nullptr);
  if (cmd_) vkFreeCommandBuffers(ctx_->device(), ctx_->commandPool(), 1, &cmd_);
  fence_ = VK_NULL_HANDLE;
  cmd_ = VK_NULL_HANDLE;
  ctx_ = nullptr;
}

}  // namespace af::vk

#include "vk/commands.h"

#include <cstring>

#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout oldLayout,
                  VkImageLayout newLayout, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = srcStage;
  b.srcAccessMask = srcAccess;
  b.dstStageMask = dstStage;
  b.dstAccessMask = dstAccess;
  b.oldLayout = oldLayout;
  b.newLayout = newLayout;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {aspect, 0, 1, 0, 1};
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = 1;
  dep.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &dep);
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  b.srcStageMask = srcStage;
  b.srcAccessMask = srcAccess;
  b.dstStageMask = dstStage;
  b.dstAccessMask = dstAccess;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.memoryBarrierCount = 1;
  dep.pMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &dep);
}

void uploadImage(const Context& ctx, const Image& image, const void* data, size_t bytes,
                 VkImageLayout finalLayout, VkPipelineStageFlags2 dstStage) {
  Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
  std::memcpy(staging.mapped(), data, bytes);
  staging.flush();
  OneShot once(ctx);
  const VkImageAspectFlags aspect = image.desc().aspect;
  imageBarrier(once.cmd(), image.handle(), aspect, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
               VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {aspect, 0, 0, 1};
  region.imageExtent = image.desc().extent;
  vkCmdCopyBufferToImage(once.cmd(), staging.handle(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         1, &region);
  imageBarrier(once.cmd(), image.handle(), aspect, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, finalLayout,
               VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, dstStage,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  once.submitAndWait();
}

Buffer uploadBuffer(const Context& ctx, const void* data, size_t bytes, VkBufferUsageFlags usage) {
  Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
  std::memcpy(staging.mapped(), data, bytes);
  staging.flush();
  Buffer buffer(ctx, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::DeviceLocal);
  OneShot once(ctx);
  const VkBufferCopy region{0, 0, bytes};
  vkCmdCopyBuffer(once.cmd(), staging.handle(), buffer.handle(), 1, &region);
  memoryBarrier(once.cmd(), VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
  once.submitAndWait();
  return buffer;
}

TimestampQueries::TimestampQueries(const Context& ctx, uint32_t count)
    : device_(ctx.device()), count_(count), periodNs_(ctx.limits().timestampPeriod) {
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = count;
  VK_CHECK(vkCreateQueryPool(device_, &info, nullptr, &pool_));
}

TimestampQueries& TimestampQueries::operator=(TimestampQueries&& o) noexcept {
  if (this != &o) {
    reset();
    device_ = std::exchange(o.device_, VK_NULL_HANDLE);
    pool_ = std::exchange(o.pool_, VK_NULL_HANDLE);
    count_ = o.count_;
    periodNs_ = o.periodNs_;
  }
  return *this;
}

void TimestampQueries::resetQueries(VkCommandBuffer cmd) { vkCmdResetQueryPool(cmd, pool_, 0, count_); }

void TimestampQueries::write(VkCommandBuffer cmd, uint32_t index, VkPipelineStageFlags2 stage) {
  vkCmdWriteTimestamp2(cmd, stage, pool_, index);
}

double TimestampQueries::millisecondsBetween(uint32_t first, uint32_t second) const {
  uint64_t a = 0, b = 0;
  VK_CHECK(vkGetQueryPoolResults(device_, pool_, first, 1, sizeof(a), &a, sizeof(a),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  VK_CHECK(vkGetQueryPoolResults(device_, pool_, second, 1, sizeof(b), &b, sizeof(b),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  return double(b - a) * periodNs_ * 1e-6;
}

void TimestampQueries::fetchAll() {
  values_.assign(count_, 0);
  VK_CHECK(vkGetQueryPoolResults(device_, pool_, 0, count_, count_ * sizeof(uint64_t), values_.data(), sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
}

double TimestampQueries::elapsedMs(uint32_t first, uint32_t second) const {
  return double(values_[second] - values_[first]) * periodNs_ * 1e-6;
}

void TimestampQueries::reset() {
  if (device_ && pool_) vkDestroyQueryPool(device_, pool_, nullptr);
  pool_ = VK_NULL_HANDLE;
  device_ = VK_NULL_HANDLE;
}

}  // namespace af::vk

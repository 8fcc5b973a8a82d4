#include "vk/descriptor_pool.h"

#include "vk/context.h"
#include "vk/vk_check.h"

namespace af::vk {

DescriptorPool::DescriptorPool(const Context& ctx, uint32_t maxSets, const std::vector<VkDescriptorPoolSize>& sizes)
    : device_(ctx.device()) {
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  info.maxSets = maxSets;
  info.poolSizeCount = uint32_t(sizes.size());
  info.pPoolSizes = sizes.data();
  VK_CHECK(vkCreateDescriptorPool(device_, &info, nullptr, &pool_));
}

DescriptorPool& DescriptorPool::operator=(DescriptorPool&& o) noexcept {
  if (this != &o) {
    reset();
    device_ = std::exchange(o.device_, VK_NULL_HANDLE);
    pool_ = std::exchange(o.pool_, VK_NULL_HANDLE);
  }
  return *this;
}

void DescriptorPool::reset() {
  if (pool_) vkDestroyDescriptorPool(device_, pool_, nullptr);
  pool_ = VK_NULL_HANDLE;
}

}  // namespace af::vk

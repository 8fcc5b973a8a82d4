// DescriptorPool: move-only owner of a VkDescriptorPool, for code that allocates descriptor sets
// itself (the viewer's Dear ImGui overlay: its Vulkan backend allocates its font set from a pool
// its user provides). The engine's own kernels and pipelines push descriptors instead.
#pragma once

#include <vulkan/vulkan.h>

#include <utility>
#include <vector>

namespace af::vk {

class Context;

class DescriptorPool {
 public:
  DescriptorPool() = default;
  // maxSets sets, each pool size as given; sets may be freed one by one.
  DescriptorPool(const Context& ctx, uint32_t maxSets, const std::vector<VkDescriptorPoolSize>& sizes);
  ~DescriptorPool() { reset(); }
  DescriptorPool(DescriptorPool&& o) noexcept { *this = std::move(o); }
  DescriptorPool& operator=(DescriptorPool&& o) noexcept;
  DescriptorPool(const DescriptorPool&) = delete;
  DescriptorPool& operator=(const DescriptorPool&) = delete;
  VkDescriptorPool handle() const { return pool_; }
  void reset();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

}  // namespace af::vk

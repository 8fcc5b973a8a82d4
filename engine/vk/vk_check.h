// VK_CHECK: always on. A failing Vulkan call throws VulkanError carrying the VkResult and the
// expression; callers that expect failures (device creation) catch it and return Result.
#pragma once

#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace af::vk {

const char* resultName(VkResult result);

class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& expression, const char* file, int line);
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// Fault injection for reliability tests: when armed, the N-th checked call from now fails
// with the given VkResult instead of the real one (0 = disarmed).
void injectFaultAfter(int callsFromNow, VkResult result);
VkResult applyInjectedFault(VkResult real);

}  // namespace af::vk

#define VK_CHECK(expr)                                                              \
  do {                                                                              \
    const VkResult afVkResult_ = ::af::vk::applyInjectedFault(expr);                \
    if (afVkResult_ < 0) throw ::af::vk::VulkanError(afVkResult_, #expr, __FILE__, __LINE__); \
  } while (0)

#include "vk/vk_check.h"

#include <atomic>

namespace af::vk {

const char* resultName(VkResult r) {
  switch (r) {
#define AF_CASE(x) case x: return #x;
    AF_CASE(VK_SUCCESS) AF_CASE(VK_NOT_READY) AF_CASE(VK_TIMEOUT) AF_CASE(VK_INCOMPLETE)
    AF_CASE(VK_ERROR_OUT_OF_HOST_MEMORY) AF_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    AF_CASE(VK_ERROR_INITIALIZATION_FAILED) AF_CASE(VK_ERROR_DEVICE_LOST)
    AF_CASE(VK_ERROR_MEMORY_MAP_FAILED) AF_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    AF_CASE(VK_ERROR_EXTENSION_NOT_PRESENT) AF_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    AF_CASE(VK_ERROR_INCOMPATIBLE_DRIVER) AF_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    AF_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED) AF_CASE(VK_ERROR_FRAGMENTED_POOL)
    AF_CASE(VK_ERROR_OUT_OF_POOL_MEMORY) AF_CASE(VK_ERROR_SURFACE_LOST_KHR)
    AF_CASE(VK_ERROR_OUT_OF_DATE_KHR) AF_CASE(VK_SUBOPTIMAL_KHR)
#undef AF_CASE
    default: return "VK_ERROR_UNKNOWN";
  }
}

VulkanError::VulkanError(VkResult result, const std::string& expression, const char* file, int line)
    : std::runtime_error(std::string(resultName(result)) + " from " + expression + " at " + file +
                         ":" + std::to_string(line)),
      result_(result) {}

namespace {
std::atomic<int> gFaultCountdown{0};
std::atomic<VkResult> gFaultResult{VK_SUCCESS};
}  // namespace

void injectFaultAfter(int callsFromNow, VkResult result) {
  gFaultResult = result;
  gFaultCountdown = callsFromNow;
}

VkResult applyInjectedFault(VkResult real) {
  if (gFaultCountdown.load(std::memory_order_relaxed) <= 0) return real;
  if (gFaultCountdown.fetch_sub(1) == 1) return gFaultResult.load();
  return real;
}

VkResult takeInjectedFault() {
  if (gFaultCountdown.load(std::memory_order_relaxed) <= 0) return VK_SUCCESS;
  if (gFaultCountdown.fetch_sub(1) == 1) return gFaultResult.load();
  return VK_SUCCESS;
}

}  // namespace af::vk

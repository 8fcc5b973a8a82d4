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
    AF_CASE(VK_ERROR_OUT_OF_DATE_KHR) AF_CASE(VK_SUBOPTIMAL_KHR) AF_CASE(VK_ERROR_INVALID_SHADER_NV)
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
thread_local int tFaultCountdown = 0;
thread_local VkResult tFaultResult = VK_SUCCESS;
thread_local int tShaderFaultCountdown = 0;

// The thread's own countdown: true when its fault is due now.
bool threadFaultDue() { return tFaultCountdown > 0 && --tFaultCountdown == 0; }
}  // namespace

void injectFaultOnThisThreadAfter(int callsFromNow, VkResult result) {
  tFaultResult = result;
  tFaultCountdown = callsFromNow < 0 ? 0 : callsFromNow;
}

void injectShaderBuildFaultOnThisThreadAfter(int pipelinesFromNow) {
  tShaderFaultCountdown = pipelinesFromNow < 0 ? 0 : pipelinesFromNow;
}

VkResult applyInjectedShaderBuildFault(VkResult real) {
  if (tShaderFaultCountdown > 0 && --tShaderFaultCountdown == 0) return VK_ERROR_INVALID_SHADER_NV;
  return real;
}

VkResult resultNamedIn(const std::string& message) {
  for (VkResult r : {VK_ERROR_DEVICE_LOST, VK_ERROR_OUT_OF_DEVICE_MEMORY, VK_ERROR_OUT_OF_HOST_MEMORY,
                     VK_ERROR_INVALID_SHADER_NV, VK_ERROR_INITIALIZATION_FAILED, VK_ERROR_OUT_OF_POOL_MEMORY,
                     VK_ERROR_FRAGMENTED_POOL, VK_ERROR_MEMORY_MAP_FAILED, VK_ERROR_TOO_MANY_OBJECTS})
    if (message.find(resultName(r)) != std::string::npos) return r;
  return VK_SUCCESS;
}

void injectFaultAfter(int callsFromNow, VkResult result) {
  gFaultResult = result;
  gFaultCountdown = callsFromNow;
}

VkResult applyInjectedFault(VkResult real) {
  if (threadFaultDue()) return tFaultResult;
  if (gFaultCountdown.load(std::memory_order_relaxed) <= 0) return real;
  if (gFaultCountdown.fetch_sub(1) == 1) return gFaultResult.load();
  return real;
}

VkResult takeInjectedFault() {
  if (threadFaultDue()) return tFaultResult;
  if (gFaultCountdown.load(std::memory_order_relaxed) <= 0) return VK_SUCCESS;
  if (gFaultCountdown.fetch_sub(1) == 1) return gFaultResult.load();
  return VK_SUCCESS;
}

}  // namespace af::vk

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
// The same countdown, taken before the call: returns the injected result when the fault is due
// (VK_CHECK then skips the real call, so an injected failure creates nothing, as a real one
// would not; wrapping an already-made call would leak the object it created), else VK_SUCCESS.
VkResult takeInjectedFault();
// The same countdown for the calling thread only, checked before the process-wide one: a
// background rebuild (apps/session) is failed on purpose whatever the frame thread calls meanwhile.
void injectFaultOnThisThreadAfter(int callsFromNow, VkResult result);
// Shader build failures: the N-th pipeline creation on the calling thread from now fails as a
// pipeline whose shaders do not compile does (VK_ERROR_INVALID_SHADER_NV); 0 disarms.
void injectShaderBuildFaultOnThisThreadAfter(int pipelinesFromNow);
VkResult applyInjectedShaderBuildFault(VkResult real);
// The VkResult whose name an error message carries (a VulkanError's text, kept by the Result
// errors that wrap it), VK_SUCCESS when it names none: how a caller tells a lost device from
// exhausted memory or a failed shader build after the error became a Result.
VkResult resultNamedIn(const std::string& message);

}  // namespace af::vk

#define VK_CHECK(expr)                                                              \
  do {                                                                              \
    VkResult afVkResult_ = ::af::vk::takeInjectedFault();                          \
    if (afVkResult_ == VK_SUCCESS) afVkResult_ = (expr);                            \
    if (afVkResult_ < 0) throw ::af::vk::VulkanError(afVkResult_, #expr, __FILE__, __LINE__); \
  } while (0)

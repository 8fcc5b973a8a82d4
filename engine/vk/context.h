// Context: instance, the chosen physical device, one logical device with a queue that does
// graphics and compute, a command pool, and the validation-layer message counters. Headless:
// no surface is required (engine/platform adds one for the viewer).
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/result.h"

namespace af::vk {

struct ContextOptions {
  // Khronos validation layer with synchronization validation. Tests turn it on; when it is
  // requested and the layer is missing, creation fails (never silently runs unvalidated).
  bool validation = false;
  // Device choice: substring of the device name or an index into vkEnumeratePhysicalDevices.
  // Empty: $ANGIOFUSE_DEVICE, else the first discrete GPU, integrated GPU, then CPU (lavapipe).
  std::string device;
  std::vector<const char*> instanceExtensions;  // e.g. surface extensions from the platform
  std::vector<const char*> deviceExtensions;
};

struct ValidationCounts {
  int errors = 0;
  int warnings = 0;
};

class Context {
 public:
  static Result<std::unique_ptr<Context>> create(const ContextOptions& options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physicalDevice_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queueFamily_; }
  VkCommandPool commandPool() const { return commandPool_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
  std::string deviceName() const { return properties_.deviceName; }
  bool isCpuDevice() const { return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU; }
  // Iterations after which the device ends an invocation's loops, all loops together (0: none).
  // llvmpipe stops at 65535 (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS) without an error: a ray
  // marcher must not need more (render/drr_renderer.cpp, projection_renderer.cpp, raycast.comp).
  int shaderLoopLimit() const { return deviceName().rfind("llvmpipe", 0) == 0 ? 65535 : 0; }
  bool validationEnabled() const { return validation_; }
  // Optional features enabled on the device when it offers them.
  bool fragmentStores() const { return fragmentStores_; }  // storage writes from fragment shaders

  uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                          VkMemoryPropertyFlags preferred = 0) const;
  bool supportsFormatFeature(VkFormat format, VkFormatFeatureFlags features) const;

  // Validation messages seen so far (errors and warnings) and the text of the last few.
  ValidationCounts validationCounts() const { return {errors_.load(), warnings_.load()}; }
  std::vector<std::string> recentValidationMessages() const;
  // For the canary test: forget messages that a test provoked on purpose.
  void acknowledgeValidationMessages(const ValidationCounts& expected);
  // Every context's messages since the process started, less the acknowledged ones, also of
  // contexts already destroyed (a live session's rebuilt devices): what a test binary checks at exit.
  static ValidationCounts processValidationCounts();

  PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet = nullptr;

 private:
  Context() = default;
  static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT type,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                      void* user);
  Status createInstance(const ContextOptions& options);
  Status pickPhysicalDevice(const ContextOptions& options);
  Status createDevice(const ContextOptions& options);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memoryProperties_{};
  bool validation_ = false;
  bool fragmentStores_ = false;

  std::atomic<int> errors_{0}, warnings_{0};
  mutable std::mutex messagesMutex_;
  std::vector<std::string> messages_;
};

}  // namespace af::vk

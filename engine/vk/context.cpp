#include "vk/context.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

#include "core/log.h"
#include "vk/vk_check.h"

namespace af::vk {

namespace {
constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool hasLayer(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

int deviceTypeRank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}
}  // namespace

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
  std::unique_ptr<Context> ctx(new Context());
  try {
    AF_TRY(ctx->createInstance(options));
    AF_TRY(ctx->pickPhysicalDevice(options));
    AF_TRY(ctx->createDevice(options));
  } catch (const VulkanError& e) {
    return makeError(ErrorCode::DeviceUnavailable, std::string("Vulkan set-up failed: ") + e.what());
  }
  return ctx;
}

Status Context::createInstance(const ContextOptions& options) {
  std::vector<const char*> layers;
  std::vector<const char*> extensions = options.instanceExtensions;
  validation_ = options.validation;
  if (validation_) {
    if (!hasLayer(kValidationLayer))
      return makeError(ErrorCode::DeviceUnavailable,
                       "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                       "(Debian package vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "angiofuse";
  app.pEngineName = "angiofuse";
  app.apiVersion = VK_API_VERSION_1_3;

  // Synchronization validation catches missing barriers, which lavapipe (in-order, CPU) would
  // otherwise hide until the code meets a real GPU.
  const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  VkDebugUtilsMessengerCreateInfoEXT messengerInfo{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messengerInfo.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messengerInfo.pfnUserCallback = &Context::debugCallback;
  messengerInfo.pUserData = this;
  if (validation_) {
    features.pNext = &messengerInfo;  // also reports messages from vkCreateInstance itself
  }

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = validation_ ? &features : nullptr;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = uint32_t(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult r = vkCreateInstance(&info, nullptr, &instance_);
  if (r != VK_SUCCESS)
    return makeError(ErrorCode::DeviceUnavailable,
                     std::string("vkCreateInstance failed: ") + resultName(r) +
                         " (is a Vulkan driver installed? Debian: mesa-vulkan-drivers)");
  if (validation_) {
    auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    VK_CHECK(createMessenger(instance_, &messengerInfo, nullptr, &messenger_));
  }
  return {};
}

Status Context::pickPhysicalDevice(const ContextOptions& options) {
  uint32_t n = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &n, nullptr));
  std::vector<VkPhysicalDevice> devices(n);
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &n, devices.data()));
  if (devices.empty())
    return makeError(ErrorCode::DeviceUnavailable,
                     "no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");

  std::string wanted = options.device;
  if (wanted.empty()) {
    const char* env = std::getenv("ANGIOFUSE_DEVICE");
    if (env) wanted = env;
  }

  std::vector<std::pair<VkPhysicalDevice, VkPhysicalDeviceProperties>> candidates;
  std::string names;
  for (size_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    names += (names.empty() ? "" : ", ") + std::to_string(i) + ": " + p.deviceName;
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    const bool byIndex = !wanted.empty() && std::all_of(wanted.begin(), wanted.end(), ::isdigit);
    if (!wanted.empty() && !(byIndex ? std::to_string(i) == wanted
                                     : std::string(p.deviceName).find(wanted) != std::string::npos))
      continue;
    candidates.push_back({devices[i], p});
  }
  if (candidates.empty())
    return makeError(ErrorCode::DeviceUnavailable,
                     wanted.empty() ? "no Vulkan 1.3 device among: " + names
                                    : "no Vulkan 1.3 device matches '" + wanted + "' among: " + names);
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return deviceTypeRank(a.second.deviceType) < deviceTypeRank(b.second.deviceType);
  });
  physicalDevice_ = candidates.front().first;
  properties_ = candidates.front().second;
  vkGetPhysicalDeviceMemoryProperties(physicalDevice_, &memoryProperties_);
  return {};
}

Status Context::createDevice(const ContextOptions& options) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice_, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice_, &n, families.data());
  bool found = false;
  for (uint32_t i = 0; i < n; ++i) {
    const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & need) == need && families[i].timestampValidBits > 0) {
      queueFamily_ = i;
      found = true;
      break;
    }
  }
  if (!found)
    return makeError(ErrorCode::DeviceUnavailable,
                     std::string(properties_.deviceName) + " has no graphics+compute queue with timestamps");

  std::vector<const char*> extensions = options.deviceExtensions;
  extensions.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  features13.synchronization2 = VK_TRUE;
  features13.dynamicRendering = VK_TRUE;
  features13.maintenance4 = VK_TRUE;  // glslang emits LocalSizeId for vulkan1.3 targets
  VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  features12.pNext = &features13;
  features12.hostQueryReset = VK_TRUE;
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  features.pNext = &features12;
  VkPhysicalDeviceFeatures offered{};
  vkGetPhysicalDeviceFeatures(physicalDevice_, &offered);
  features.features.fragmentStoresAndAtomics = offered.fragmentStoresAndAtomics;

  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.pNext = &features;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult r = vkCreateDevice(physicalDevice_, &info, nullptr, &device_);
  if (r != VK_SUCCESS)
    return makeError(ErrorCode::DeviceUnavailable, std::string("vkCreateDevice on ") +
                                                       properties_.deviceName + " failed: " + resultName(r));
  fragmentStores_ = offered.fragmentStoresAndAtomics == VK_TRUE;
#if defined(__SANITIZE_ADDRESS__)
  // LeakSanitizer scans at exit, after the loader has unloaded the layer and the driver: their
  // never-freed globals would be reported from "<unknown module>". Marking the loaded libraries
  // RTLD_NODELETE (RTLD_NOLOAD: nothing new is loaded) keeps them attributable, and
  // tools/lsan.supp drops exactly those blocks. Sanitizer builds only.
  for (const char* lib : {"libVkLayer_khronos_validation.so", "libvulkan_lvp.so"})
    (void)dlopen(lib, RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD | RTLD_NODELETE);
#endif
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
  cmdPushDescriptorSet = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
      vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));

  VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = queueFamily_;
  VK_CHECK(vkCreateCommandPool(device_, &poolInfo, nullptr, &commandPool_));
  logDebug(std::string("Vulkan device: ") + properties_.deviceName);
  return {};
}

Context::~Context() {
  if (device_) {
    vkDeviceWaitIdle(device_);  // shutdown only: every owner is gone by now
    if (commandPool_) vkDestroyCommandPool(device_, commandPool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                                 VkMemoryPropertyFlags preferred) const {
  for (int pass = 0; pass < 2; ++pass) {
    const VkMemoryPropertyFlags want = pass == 0 ? (required | preferred) : required;
    for (uint32_t i = 0; i < memoryProperties_.memoryTypeCount; ++i)
      if ((typeBits & (1u << i)) && (memoryProperties_.memoryTypes[i].propertyFlags & want) == want)
        return i;
  }
  throw VulkanError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "findMemoryType: no suitable memory type", __FILE__, __LINE__);
}

bool Context::supportsFormatFeature(VkFormat format, VkFormatFeatureFlags features) const {
  VkFormatProperties p;
  vkGetPhysicalDeviceFormatProperties(physicalDevice_, format, &p);
  return (p.optimalTilingFeatures & features) == features;
}

std::vector<std::string> Context::recentValidationMessages() const {
  std::lock_guard<std::mutex> lock(messagesMutex_);
  return messages_;
}

namespace {
std::atomic<int> gProcessErrors{0}, gProcessWarnings{0};
}  // namespace

void Context::acknowledgeValidationMessages(const ValidationCounts& expected) {
  errors_ -= expected.errors;
  warnings_ -= expected.warnings;
  gProcessErrors -= expected.errors;
  gProcessWarnings -= expected.warnings;
}

ValidationCounts Context::processValidationCounts() { return {gProcessErrors.load(), gProcessWarnings.load()}; }

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                      void* user) {
  auto* self = static_cast<Context*>(user);
  const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  (error ? self->errors_ : self->warnings_)++;
  (error ? gProcessErrors : gProcessWarnings)++;
  const std::string text = std::string(error ? "validation error: " : "validation warning: ") +
                           (data->pMessageIdName ? data->pMessageIdName : "") + " " + data->pMessage;
  logMessage(error ? LogLevel::Error : LogLevel::Warn, text);
  std::lock_guard<std::mutex> lock(self->messagesMutex_);
  self->messages_.push_back(text);
  if (self->messages_.size() > 32) self->messages_.erase(self->messages_.begin());
  return VK_FALSE;
}

}  // namespace af::vk

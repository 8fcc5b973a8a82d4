// Buffer: move-only owner of a VkBuffer and its memory. Host-visible buffers stay mapped.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <utility>

namespace af::vk {

class Context;

enum class MemoryUse {
  DeviceLocal,  // GPU-only (on lavapipe all memory is host memory, but the path stays honest)
  Upload,       // host-visible, coherent: staging and per-frame constants
  Readback,     // host-visible, cached where available: results read by the CPU
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use);
  ~Buffer() { reset(); }
  Buffer(Buffer&& o) noexcept { *this = std::move(o); }
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }
  template <typename T> T* as() const { return static_cast<T*>(mapped_); }
  // Makes host writes visible (non-coherent memory) / device writes visible to the host.
  void flush() const;
  void invalidate() const;
  void reset();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  bool coherent_ = true;
};

}  // namespace af::vk

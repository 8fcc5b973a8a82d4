// Replaces the global operator new of the test_io binary to record the largest single request,
// so tests can prove that a reader refused a lying header *before* allocating what it claimed.
// (std::vector, and so every buffer in engine/io, allocates through operator new; C libraries
// using malloc are not seen, but none of them is handed a header-derived size by our code.)
#include "unit/io/alloc_probe.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<size_t> gLargest{0};

void record(size_t size) {
  size_t seen = gLargest.load(std::memory_order_relaxed);
  while (size > seen && !gLargest.compare_exchange_weak(seen, size, std::memory_order_relaxed)) {
  }
}

void* allocate(size_t size) {
  record(size);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}

void* allocateAligned(size_t size, std::align_val_t align) {
  record(size);
  const size_t a = std::max(size_t(align), sizeof(void*));
  // aligned_alloc wants a size that is a multiple of the alignment.
  if (void* p = std::aligned_alloc(a, (std::max<size_t>(size, 1) + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
}  // namespace

namespace af::test {
void resetLargestAllocation() { gLargest.store(0); }
size_t largestAllocation() { return gLargest.load(); }
}  // namespace af::test

// Every replaceable form is replaced, so that no allocation made by one runtime (ours, or a
// sanitizer's) is ever freed by the other.
void* operator new(size_t size) { return allocate(size); }
void* operator new[](size_t size) { return allocate(size); }
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  try { return allocate(size); } catch (...) { return nullptr; }
}
void* operator new[](size_t size, const std::nothrow_t&) noexcept {
  try { return allocate(size); } catch (...) { return nullptr; }
}
void* operator new(size_t size, std::align_val_t align) { return allocateAligned(size, align); }
void* operator new[](size_t size, std::align_val_t align) { return allocateAligned(size, align); }
void* operator new(size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  try { return allocateAligned(size, align); } catch (...) { return nullptr; }
}
void* operator new[](size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  try { return allocateAligned(size, align); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

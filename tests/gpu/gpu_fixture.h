// One validated Vulkan context per GPU test binary. Every GPU test ends with
// AF_CHECK_NO_VALIDATION_MESSAGES(), and main() fails the binary if any validation error or
// warning was reported anywhere that a test did not provoke on purpose (the canary).
#pragma once

#include <catch2/catch.hpp>

#include "core/result.h"
#include "vk/context.h"

namespace af::test {

// Creates the context on first use, with the Khronos validation layer (and synchronization
// validation) on. A missing device or layer fails the calling test loudly.
vk::Context& gpu();
bool gpuAvailable();

std::string validationReport(const vk::Context& ctx);

// A kernel asked for rays of more samples than the device runs in a shader's loops: refused with
// the step that fits where the device has a limit (lavapipe, vk::Context::shaderLoopLimit),
// done where it has none.
template <typename T>
void checkRefusedAtLoopLimit(const Result<T>& r) {
  if (gpu().shaderLoopLimit() > 0) {
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK(r.error().message.find("ends a shader's loops after 65535 iterations") != std::string::npos);
    CHECK(r.error().message.find("use a step of at least") != std::string::npos);
  } else {
    CHECK(r.ok());
  }
}

}  // namespace af::test

#define AF_REQUIRE_GPU()                                          \
  do {                                                            \
    INFO("no validated Vulkan context (see the message above)"); \
    REQUIRE(::af::test::gpuAvailable());                          \
  } while (0)

#define AF_CHECK_NO_VALIDATION_MESSAGES()                                   \
  do {                                                                      \
    const auto afCounts_ = ::af::test::gpu().validationCounts();            \
    INFO(::af::test::validationReport(::af::test::gpu()));                  \
    CHECK(afCounts_.errors == 0);                                           \
    CHECK(afCounts_.warnings == 0);                                         \
  } while (0)

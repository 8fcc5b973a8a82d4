// One validated Vulkan context per GPU test binary. Every GPU test ends with
// AF_CHECK_NO_VALIDATION_MESSAGES(), and main() fails the binary if any validation error or
// warning was reported anywhere that a test did not provoke on purpose (the canary).
#pragma once

#include <catch2/catch.hpp>

#include "vk/context.h"

namespace af::test {

// Creates the context on first use, with the Khronos validation layer (and synchronization
// validation) on. A missing device or layer fails the calling test loudly.
vk::Context& gpu();
bool gpuAvailable();

std::string validationReport(const vk::Context& ctx);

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

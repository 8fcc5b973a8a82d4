// Test-only: the largest single operator-new request since the last reset (see alloc_probe.cpp).
#pragma once

#include <cstddef>

namespace af::test {
void resetLargestAllocation();
size_t largestAllocation();
}  // namespace af::test

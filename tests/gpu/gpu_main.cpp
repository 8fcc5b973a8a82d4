// Main of the GPU test binary: besides Catch2's verdict, any validation message left
// unacknowledged at exit fails the run, even if the test that caused it forgot to check.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>

#include "support/test_paths.h"

namespace af::test {
void destroyGpuContext();
int unexpectedValidationMessages();
}  // namespace af::test

int main(int argc, char* argv[]) {
  if (af::test::sharedDataRequiredButMissing()) return af::test::kSkipExitCode;
  int result = Catch::Session().run(argc, argv);
  const int messages = af::test::unexpectedValidationMessages();
  af::test::destroyGpuContext();
  if (messages > 0) {
    std::fprintf(stderr, "FAILED: %d Vulkan validation message(s) were reported during the run\n", messages);
    if (result == 0) result = 1;
  }
  return result;
}

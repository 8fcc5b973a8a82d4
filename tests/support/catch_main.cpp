// Catch2 main shared by every test binary. A binary registered as a shared-data test gets
// AF_REQUIRE_SHARED_DATA=1 and exits 77 (ctest: skipped) with a loud message when the data
// folder is absent, so missing data never counts as a pass; AF_REQUIRE_PROGRAM does the same for
// a program the tests need (xvfb-run for the viewer's window tests).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "support/test_paths.h"

int main(int argc, char* argv[]) {
  if (af::test::sharedDataRequiredButMissing() || af::test::requiredProgramMissing()) return af::test::kSkipExitCode;
  return Catch::Session().run(argc, argv);
}

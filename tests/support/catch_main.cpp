// Catch2 main shared by every test binary. A binary registered as a shared-data test gets
// AF_REQUIRE_SHARED_DATA=1 and exits 77 (ctest: skipped) with a loud message when the data
// folder is absent, so missing data never counts as a pass.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>

#include "support/test_paths.h"

int main(int argc, char* argv[]) {
  const char* require = std::getenv("AF_REQUIRE_SHARED_DATA");
  if (require && std::string(require) == "1" && af::test::sharedDataDir().empty()) {
    std::fprintf(stderr,
                 "\n*** SKIPPED: ../shared/data is missing (set AF_SHARED_DATA); the tests that "
                 "read real volumes did not run ***\n\n");
    return 77;
  }
  return Catch::Session().run(argc, argv);
}

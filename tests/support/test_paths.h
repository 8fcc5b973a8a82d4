// Where tests find their data: tests/data in the repository and ../shared/data beside it.
#pragma once

#include <string>

namespace af::test {

// tests/data of this repository (crafted bad-input corpus, small fixtures).
std::string testDataDir();
// ../shared/data (override with $AF_SHARED_DATA); empty string if it does not exist.
std::string sharedDataDir();
// Full path of a file in ../shared/data, or "" when the folder is missing.
std::string sharedDataFile(const std::string& name);
// For test mains: true (after a loud message on stderr) when this binary was registered as a
// shared-data test (AF_REQUIRE_SHARED_DATA=1) and the folder is missing; main() then exits 77,
// which ctest reports as skipped.
bool sharedDataRequiredButMissing();
// The same for a program a binary's tests need (AF_REQUIRE_PROGRAM=xvfb-run, the viewer's window
// tests): missing from PATH, main() exits 77.
bool requiredProgramMissing();
constexpr int kSkipExitCode = 77;
// A fresh temporary directory for one test's outputs, removed when the test program exits
// (set AF_KEEP_TEST_DIRS=1 to keep it).
std::string makeTempDir(const std::string& prefix);

}  // namespace af::test

// Use inside a TEST_CASE that needs ../shared/data: the data-test binaries exit 77 (skipped)
// before reaching here when the folder is missing; this guards direct runs too.
#define AF_REQUIRE_SHARED_DATA()                                                        \
  do {                                                                                  \
    if (::af::test::sharedDataDir().empty()) {                                          \
      WARN("SKIPPED: ../shared/data is missing; set AF_SHARED_DATA to the data folder"); \
      return;                                                                           \
    }                                                                                   \
  } while (0)

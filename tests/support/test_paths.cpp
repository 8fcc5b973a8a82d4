#include "support/test_paths.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>
#include <unistd.h>

namespace af::test {

std::string testDataDir() { return AF_TEST_DATA_DIR; }

std::string sharedDataDir() {
  const char* env = std::getenv("AF_SHARED_DATA");
  const std::string dir = env && *env ? env : AF_DEFAULT_SHARED_DATA_DIR;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return "";
  return std::filesystem::weakly_canonical(dir, ec).string();
}

std::string sharedDataFile(const std::string& name) {
  const std::string dir = sharedDataDir();
  return dir.empty() ? "" : dir + "/" + name;
}

bool sharedDataRequiredButMissing() {
  const char* require = std::getenv("AF_REQUIRE_SHARED_DATA");
  if (!require || std::string(require) != "1" || !sharedDataDir().empty()) return false;
  std::fprintf(stderr,
               "\n*** SKIPPED: ../shared/data is missing (set AF_SHARED_DATA); the tests that read real "
               "volumes did not run ***\n\n");
  return true;
}

bool requiredProgramMissing() {
  const char* program = std::getenv("AF_REQUIRE_PROGRAM");
  if (!program || !*program) return false;
  if (std::system(("command -v '" + std::string(program) + "' >/dev/null 2>&1").c_str()) == 0) return false;
  std::fprintf(stderr, "\n*** SKIPPED: %s is not installed (tools/install-deps.sh installs it); the tests that need it "
                       "did not run ***\n\n", program);
  return true;
}

namespace {
// The folders makeTempDir made, removed when the test program exits (AF_KEEP_TEST_DIRS=1 keeps
// them for a look after a failure). A forked child leaves with _exit and removes nothing.
class TempDirRegistry {
 public:
  void add(const std::filesystem::path& dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(dir);
  }
  ~TempDirRegistry() {
    const char* keep = std::getenv("AF_KEEP_TEST_DIRS");
    if (keep && std::string(keep) == "1") return;
    for (const auto& dir : dirs_) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};
TempDirRegistry& tempDirs() {
  static TempDirRegistry registry;
  return registry;
}
}  // namespace

std::string makeTempDir(const std::string& prefix) {
  TempDirRegistry& registry = tempDirs();
  static std::atomic<int> counter{0};
  const auto base = std::filesystem::temp_directory_path() /
                    ("angiofuse-test-" + std::to_string(::getpid()) + "-" + prefix + "-" +
                     std::to_string(counter++));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  registry.add(base);
  return base.string();
}

}  // namespace af::test

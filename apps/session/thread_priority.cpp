#include "apps/session/thread_priority.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <string>

namespace af::app {

namespace {
int thisThreadId() { return int(syscall(SYS_gettid)); }
}  // namespace

void lowerThisThreadPriority(int nice) { (void)setpriority(PRIO_PROCESS, id_t(thisThreadId()), nice); }

std::vector<int> processThreadIds() {
  std::vector<int> ids;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.empty() && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; }))
      ids.push_back(std::stoi(name));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<int> threadsStartedBetween(const std::vector<int>& before, const std::vector<int>& after) {
  std::vector<int> started;
  std::set_difference(after.begin(), after.end(), before.begin(), before.end(), std::back_inserter(started));
  return started;
}

bool matchThisThreadPriority(const std::vector<int>& threads) {
  errno = 0;
  const int nice = getpriority(PRIO_PROCESS, id_t(thisThreadId()));
  if (nice == -1 && errno != 0) return false;
  bool ok = true;
  for (int tid : threads)
    if (setpriority(PRIO_PROCESS, id_t(tid), nice) != 0 && errno != ESRCH) ok = false;  // ESRCH: it has ended
  return ok;
}

}  // namespace af::app

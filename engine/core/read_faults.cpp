#include "core/read_faults.h"

#include <atomic>

namespace af {

namespace {
std::atomic<int> countdown{0};
}  // namespace

void injectReadFaultAfter(int readsFromNow) { countdown.store(readsFromNow < 0 ? 0 : readsFromNow); }

Status checkInjectedReadFault(const std::string& path) {
  if (countdown.load(std::memory_order_relaxed) == 0) return {};
  if (countdown.fetch_sub(1) != 1) return {};
  return makeError(ErrorCode::IoError, "'" + path + "': read failed: Input/output error (injected fault)");
}

}  // namespace af

#include "core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace af {

namespace {
std::atomic<LogLevel> gLevel{LogLevel::Info};
std::mutex gMutex;
const char* levelName(LogLevel l) {
  switch (l) {
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warn: return "warning";
    case LogLevel::Error: return "error";
  }
  return "";
}
}  // namespace

void setLogLevel(LogLevel level) { gLevel = level; }

void logMessage(LogLevel level, const std::string& message) {
  if (level < gLevel.load()) return;
  std::lock_guard<std::mutex> lock(gMutex);
  std::fprintf(stderr, "angiofuse [%s] %s\n", levelName(level), message.c_str());
}

}  // namespace af

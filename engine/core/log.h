// Logging to stderr (stdout is reserved for each command's JSON result).
#pragma once

#include <string>

namespace af {

enum class LogLevel { Debug, Info, Warn, Error };

void setLogLevel(LogLevel level);
void logMessage(LogLevel level, const std::string& message);
inline void logInfo(const std::string& m) { logMessage(LogLevel::Info, m); }
inline void logWarn(const std::string& m) { logMessage(LogLevel::Warn, m); }
inline void logError(const std::string& m) { logMessage(LogLevel::Error, m); }
inline void logDebug(const std::string& m) { logMessage(LogLevel::Debug, m); }

}  // namespace af

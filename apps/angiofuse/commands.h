// One registration function per subcommand (one file each: cmd_<name>.cpp). Each adds its
// CLI11 subcommand and a callback that prints one JSON object on stdout as its last output,
// or throws CommandError, which main() turns into a message on stderr and a non-zero exit.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/result.h"
#include "geometry/calibration.h"
#include "geometry/carm_pose.h"

namespace af::app {

struct CommandError : std::runtime_error {
  CommandError(const std::string& message, int exitCode = 1)
      : std::runtime_error(message), exitCode(exitCode) {}
  int exitCode;
};

// Unwraps a Result or throws CommandError with its message.
template <typename T>
T unwrap(Result<T> result) {
  if (!result.ok()) throw CommandError(result.error().message);
  return std::move(result).value();
}
inline void check(const Status& status) {
  if (!status.ok()) throw CommandError(status.error().message);
}

void registerInfoCommand(CLI::App& app);
void registerPhantomCommand(CLI::App& app);
void registerCarmCommand(CLI::App& app);
void registerDemoCommand(CLI::App& app);
void registerSegmentCommand(CLI::App& app);
void registerDrrCommand(CLI::App& app);
void registerFluoroCommand(CLI::App& app);

// A pose file (--carm POSE.json) with its calibration: the file's "calibration" entry unless
// calibrationOverride is given. Throws CommandError naming the command and the file.
struct CarmSetup {
  geometry::CarmPose pose;
  std::optional<geometry::CalibrationTable> calibration;
  std::string calibrationPath;
};
CarmSetup loadCarmSetup(const std::string& command, const std::string& poseFile, const std::string& calibrationOverride);
void registerRenderCommand(CLI::App& app);
void registerRegisterCommand(CLI::App& app);
void registerVrCommand(CLI::App& app);
void registerMprCommand(CLI::App& app);
void registerEndoscopeCommand(CLI::App& app);
void registerPickCommand(CLI::App& app);
void registerFlyCommand(CLI::App& app);
void registerAnalyzeCommand(CLI::App& app);
void registerMotionCheckCommand(CLI::App& app);

}  // namespace af::app

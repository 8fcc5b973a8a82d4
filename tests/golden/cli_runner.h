// Runs the angiofuse command line as a subprocess for the end-to-end tests: exit code, stdout
// (the JSON result is its last object) and stderr.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace af::test {

struct CliResult {
  int exitCode = -1;
  std::string out, err;
  nlohmann::json json() const;  // parses stdout; null when it is not one JSON object
};

// args are passed through the shell: quote paths with spaces yourself.
CliResult runCli(const std::string& args);
// The same for another program of the project (e.g. tracePath()).
CliResult runProgram(const std::string& program, const std::string& args);
// Runs program with exactly these arguments (no shell), stdin from /dev/null, killed after
// timeoutSeconds (exit code 124, timedOut set). A signal gives 128 + its number.
struct ArgvResult : CliResult {
  bool timedOut = false;
  double seconds = 0.0;
};
ArgvResult runArgv(const std::string& program, const std::vector<std::string>& args, double timeoutSeconds);
std::string cliPath();
std::string tracePath();   // angiofuse-trace
std::string viewerPath();  // angiofuse-viewer

}  // namespace af::test

// Runs the angiofuse command line as a subprocess for the end-to-end tests: exit code, stdout
// (the JSON result is its last object) and stderr.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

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
std::string cliPath();
std::string tracePath();   // angiofuse-trace
std::string viewerPath();  // angiofuse-viewer

}  // namespace af::test

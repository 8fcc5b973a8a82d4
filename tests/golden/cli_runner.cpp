#include "golden/cli_runner.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "support/test_paths.h"

namespace af::test {

std::string cliPath() { return AF_CLI_PATH; }
std::string tracePath() { return AF_TRACE_PATH; }
std::string viewerPath() { return AF_VIEWER_PATH; }

nlohmann::json CliResult::json() const {
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

CliResult runCli(const std::string& args) { return runProgram(cliPath(), args); }

CliResult runProgram(const std::string& program, const std::string& args) {
  static int counter = 0;
  const std::string dir = makeTempDir("cli");
  const std::string outFile = dir + "/out" + std::to_string(counter) + ".txt";
  const std::string errFile = dir + "/err" + std::to_string(counter++) + ".txt";
  const std::string command = program + " " + args + " >" + outFile + " 2>" + errFile + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(outFile);
  r.err = slurp(errFile);
  return r;
}

}  // namespace af::test

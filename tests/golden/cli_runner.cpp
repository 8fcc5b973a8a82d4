#include "golden/cli_runner.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <thread>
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

ArgvResult runArgv(const std::string& program, const std::vector<std::string>& args, double timeoutSeconds) {
  static int counter = 0;
  const std::string dir = makeTempDir("argv");
  const std::string outFile = dir + "/out" + std::to_string(counter) + ".txt";
  const std::string errFile = dir + "/err" + std::to_string(counter++) + ".txt";
  ArgvResult r;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int in = open("/dev/null", O_RDONLY), out = open(outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600),
              err = open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (in < 0 || out < 0 || err < 0) _exit(126);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeoutSeconds) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exitCode = r.timedOut ? 124 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  auto slurp = [](const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  r.out = slurp(outFile);
  r.err = slurp(errFile);
  std::remove(outFile.c_str());
  std::remove(errFile.c_str());
  return r;
}

}  // namespace af::test

// The command-line regression corpus, tests/data/cli_regressions/*.json: one refused command per
// file (format: tests/data/README.md), first those of issue 18, found by a
// mutation fuzzer of the command line. The files are data so that the project's own fuzzer can
// take them as seeds. Every case runs the binary end to end and gets the same checks: its exit
// code, fragments of its stderr, no "internal error" and no crash, and nothing in its folder
// created, removed or replaced (a refused command leaves no file that looks valid, and never
// turns a FIFO, device, socket or link into a regular file).
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "golden/cli_runner.h"
#include "support/special_files.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kCorpus = test::testDataDir() + "/cli_regressions";

// Every item of issue 18; each must have at least one case, so that deleting a file is noticed.
const std::set<std::string> kIssue18Items = {
    "output-not-regular", "output-symlink", "nifti-gzip-trailer", "ply-layout", "scene-rigid",
    "transfer-function-keys", "non-finite-geometry", "png-checksum", "decompression-bomb",
    "empty-value", "nan-option", "nul-file-name", "segment-nan", "messages"};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string substitute(std::string text, const std::map<std::string, std::string>& vars) {
  for (const auto& [key, value] : vars)
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

std::string shellQuote(const std::string& arg) {
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The arguments, each substituted and quoted for the shell, each after a space.
std::string commandLine(const json& args, const std::map<std::string, std::string>& vars) {
  std::string out;
  for (const json& a : args) out.append(" ").append(shellQuote(substitute(a.get<std::string>(), vars)));
  return out;
}

// What a path is, without following links: type, inode and size. A rename over a file gives it
// a new inode, so "replaced" shows even when the name and type stay.
struct Entry {
  mode_t type = 0;
  ino_t inode = 0;
  off_t size = 0;
  bool operator==(const Entry&) const = default;
};
Entry entryOf(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return {};
  return {mode_t(st.st_mode & S_IFMT), st.st_ino, S_ISREG(st.st_mode) ? st.st_size : 0};
}
std::map<std::string, Entry> snapshot(const std::string& dir) {
  std::map<std::string, Entry> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); it.increment(ec))
    out[fs::relative(it->path(), dir).string()] = entryOf(it->path().string());
  return out;
}

// Creates one input of a case; false (with a reason) where this machine cannot (a device node
// needs CAP_MKNOD).
bool makeInput(const std::string& path, const json& spec, const std::map<std::string, std::string>& vars,
               std::string& skip) {
  fs::create_directories(fs::path(path).parent_path());
  if (spec.contains("text")) {
    std::ofstream(path, std::ios::binary) << substitute(spec["text"].get<std::string>(), vars);
  } else if (spec.contains("json")) {
    std::ofstream(path, std::ios::binary) << substitute(spec["json"].dump(), vars);
  } else if (spec.contains("hex")) {
    const std::string hex = spec["hex"].get<std::string>();
    std::string bytes;
    for (size_t k = 0; k + 1 < hex.size(); k += 2) bytes += char(std::stoi(hex.substr(k, 2), nullptr, 16));
    std::ofstream out(path, std::ios::binary);
    for (int r = 0; r < spec.value("repeat", 1); ++r) out << bytes;
  } else if (spec.contains("copy")) {
    fs::copy_file(substitute(spec["copy"].get<std::string>(), vars), path);
  } else if (spec.contains("fifo")) {
    REQUIRE(::mkfifo(path.c_str(), 0644) == 0);
  } else if (spec.contains("directory")) {
    fs::create_directories(path);
  } else if (spec.contains("symlink")) {
    fs::create_symlink(substitute(spec["symlink"].get<std::string>(), vars), path);
  } else if (spec.contains("socket")) {
    REQUIRE(test::makeSocketFile(path));
  } else if (spec.contains("null_device")) {
    // A character device like /dev/null, made inside the case's folder: the real /dev/null
    // must never be an output of a test, since the bug replaced it.
    if (::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
      skip = "cannot create a device node here (" + std::string(std::strerror(errno)) + ")";
      return false;
    }
  } else {
    FAIL("unknown input kind in " << spec.dump());
  }
  return true;
}

std::vector<std::string> caseFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(kCorpus))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

void runCase(const std::string& file) {
  const std::string name = fs::path(file).stem().string();
  const json c = json::parse(slurp(file));
  INFO("case " << name << ": " << c.value("what", ""));
  const std::string dir = test::makeTempDir("cli-regression-" + name);
  const std::map<std::string, std::string> vars = {
      {"{tmp}", dir}, {"{data}", test::testDataDir()}, {"{tests}", test::testDataDir() + "/.."}};

  std::string skip;
  const json files = c.value("files", json::object());
  for (const auto& [input, spec] : files.items())
    if (!makeInput(dir + "/" + input, spec, vars, skip)) {
      WARN("SKIPPED case " << name << ": " << skip);
      return;
    }
  const json setups = c.value("setup", json::array());
  for (const json& setup : setups) {
    const std::string args = commandLine(setup, vars);
    const test::CliResult r = test::runCli(args);
    INFO("setup" << args << ": " << r.err);
    REQUIRE(r.exitCode == 0);
  }

  const auto before = snapshot(dir);
  const std::string args = commandLine(c.at("args"), vars);
  const std::string programName = c.value("program", "angiofuse");
  const std::string program = programName == "angiofuse-trace" ? test::tracePath() : test::cliPath();
  // A hang (a FIFO opened for reading) must fail the case, not stall the suite.
  const test::CliResult r = test::runProgram("timeout 60 " + program, args);
  INFO(programName << args << "\nexit " << r.exitCode << "\nstdout: " << r.out << "\nstderr: " << r.err);

  CHECK(r.exitCode == c.at("exit").get<int>());
  CHECK(r.exitCode < 124);  // 124: timeout; >= 128: a signal
  for (const json& fragment : c.at("stderr")) CHECK(r.err.find(substitute(fragment.get<std::string>(), vars)) != std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
  const auto after = snapshot(dir);
  for (const auto& [path, entry] : after) {
    INFO("after the run: " << path);
    CHECK(before.count(path) == 1);  // nothing left behind (output, temporary)
  }
  for (const auto& [path, entry] : before) {
    INFO("before the run: " << path);
    CHECK((after.count(path) == 1 && after.at(path) == entry));  // nothing removed or replaced
  }
}

}  // namespace

TEST_CASE("cli regressions: every case of the corpus is refused cleanly and changes nothing", "[golden][cli][regressions]") {
  const std::vector<std::string> files = caseFiles();
  REQUIRE(files.size() >= kIssue18Items.size());
  for (const std::string& file : files) {
    DYNAMIC_SECTION(fs::path(file).filename().string()) { runCase(file); }
  }
}

TEST_CASE("cli regressions: the corpus covers every item of issue 18 and each case is in the README", "[golden][cli][regressions]") {
  const std::string readme = slurp(test::testDataDir() + "/README.md");
  std::set<std::string> covered;
  for (const std::string& file : caseFiles()) {
    const json c = json::parse(slurp(file));
    INFO(file);
    REQUIRE(c.contains("args"));
    REQUIRE(c.contains("exit"));
    CHECK(c.at("exit").get<int>() != 0);
    REQUIRE(c.contains("stderr"));
    CHECK_FALSE(c.at("stderr").empty());
    if (c.value("issue", 0) == 18) {
      CHECK(kIssue18Items.count(c.value("item", "")) == 1);
      covered.insert(c.value("item", ""));
    }
    const std::string quoted = std::string("`").append(fs::path(file).filename().string()).append("`");
    CHECK(readme.find(quoted) != std::string::npos);
  }
  for (const std::string& item : kIssue18Items) {
    INFO("issue 18 item without a case: " << item);
    CHECK(covered.count(item) == 1);
  }
}

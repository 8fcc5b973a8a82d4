// A seeded fuzzer of the command line itself (issue 17): valid invocations of every subcommand,
// built on the files of one `demo` run, are mutated — values replaced by edge values (NaN,
// infinities, 1e308, 1e-320, huge and negative integers, empty and very long strings), input
// paths replaced by special files (a FIFO, a folder, /dev/zero, an empty file, a symlink loop,
// random bytes) or by mutated copies of the JSON, PLY and NIfTI inputs (byte flips, truncation,
// keys deleted, values of the wrong type), options dropped, repeated, swapped or borrowed from
// other subcommands — and run without a shell. Every run must end by itself within the timeout,
// by exit code (never a signal), without "internal error" (that means a bug), with a message on
// stderr when it fails, and leave no file in its output folder when it fails.
//
// Budget: AF_CLI_FUZZ_EXECUTIONS (default 60: the CI run), AF_CLI_FUZZ_SEED (default 1). A
// failure prints the seed, the execution and the exact argv, and writes it as a case of the
// command-line regression corpus (tests/data/cli_regressions format) to
// $TMPDIR/angiofuse-cli-fuzz-failures/ for promotion.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

#include "golden/cli_runner.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;

namespace {

struct Seed {
  std::string command;
  std::vector<std::string> args;  // {in:NAME} input fixture, {out} the run's output folder
  int weight = 4;                 // slow commands are picked less often
};

// Options whose value is an output path (written into the run's output folder).
bool isOutputOption(const std::string& option) {
  return option.rfind("--out", 0) == 0 || option == "--save-pose" || option == "--line-integrals" ||
         option == "--masks" || option == "--labels" || option == "--centrelines";
}

std::vector<Seed> seeds() {
  return {
      {"info", {"--in", "{in:angio}"}, 4},
      {"phantom", {"--kind", "angio", "--size", "16", "--out", "{out}/p.nii.gz"}, 3},
      {"carm", {"--primary", "10", "--secondary", "5", "--sid", "1200", "--sod", "800", "--detector-px", "48", "48",
                "--pixel-mm", "0.8", "--point", "0", "0", "0", "--save-pose", "{out}/pose.json"}, 4},
      {"carm", {"--carm", "{in:pose}", "--point", "1", "2", "3"}, 3},
      {"segment", {"--in", "{in:angio}", "--out", "{out}/m.ply", "--smooth", "2"}, 3},
      {"drr", {"--in", "{in:ct}", "--carm", "{in:pose}", "--out", "{out}/d.png", "--step-mm", "2"}, 3},
      {"register", {"--fixed", "{in:ct}", "--moving", "{in:ct}", "--out", "{out}/T.json", "--levels", "1", "--init",
                    "{in:transform}"}, 2},
      {"render", {"--scene", "{in:scene}", "--out", "{out}/r.png"}, 3},
      {"vr", {"--in", "{in:angio}", "--out", "{out}/v.png", "--width", "24", "--height", "24", "--tf", "{in:tf}"}, 4},
      {"vr", {"--in", "{in:angio}", "--out", "{out}/v.png", "--width", "24", "--height", "24", "--mode", "mip",
              "--azimuth-deg", "30"}, 3},
      {"mpr", {"--in", "{in:angio}", "--out", "{out}/m.png", "--plane", "oblique", "--normal", "1", "1", "0",
               "--width", "24", "--height", "24", "--thickness-mm", "4"}, 3},
      {"endoscope", {"--in", "{in:angio}", "--out", "{out}/e.png", "--eye", "0", "0", "0", "--dir", "0", "1", "0",
                     "--width", "24", "--height", "24"}, 4},
      {"pick", {"--in", "{in:angio}", "--eye", "0", "0", "0", "--dir", "0", "1", "0", "--opacity-threshold", "0.3",
                "--ruler-dir", "0", "-1", "0"}, 4},
      {"fly", {"--in", "{in:angio}", "--centrelines", "{in:centrelines}", "--out", "{out}/fly", "--width", "16",
               "--height", "16", "--max-frames", "3"}, 2},
      {"analyze", {"--in", "{in:angio}", "--out", "{out}/report.json", "--centrelines", "{out}/lines.json"}, 2},
      {"fluoro", {"--carm", "{in:pose}", "--out", "{out}/fl", "--frames", "1", "--size", "small"}, 1},
      {"motion-check", {"--volume", "{in:ct}", "--carm", "{in:pose}", "--frame", "{in:frame}", "--check-size", "32"}, 2},
  };
}

const std::vector<std::string> kEdgeValues = {
    "nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "0", "-0", "-1", "2147483648", "-2147483649",
    "99999999999999999999999", "1e9", "", " ", "abc", "0x10", "1,5", "--", "-", std::string(4000, '9'),
    std::string(300, 'a'), "\t", "1e", "+", "0.5.5"};

struct Fixture {
  std::string dir;
  std::map<std::string, std::string> inputs;  // name -> path
  std::vector<std::string> specialPaths;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.dir = test::makeTempDir("cli-fuzz");
    const auto demo = test::runCli("demo --out " + x.dir + "/demo --size small --frames 1");
    REQUIRE(demo.exitCode == 0);
    const std::string d = x.dir + "/demo/";
    x.inputs = {{"angio", d + "angio.nii.gz"},
                {"ct", d + "ct.nii.gz"},
                {"pose", d + "carm_frame_000.json"},
                {"scene", d + "scene.json"},
                {"transform", d + "registered_moving_from_fixed.json"},
                {"mesh", d + "vessels.ply"},
                {"frame", d + "fluoro_frame_000.png"}};
    std::ofstream(x.dir + "/tf.json") << R"([{"value": 0, "rgb": [0, 0, 0], "extinction_per_mm": 0},
      {"value": 300, "rgb": [1, 0.5, 0.4], "extinction_per_mm": 1.5}])";
    x.inputs["tf"] = x.dir + "/tf.json";
    const auto lines = test::runCli("analyze --in " + x.inputs["angio"] + " --out " + x.dir + "/report.json --centrelines " +
                                    x.dir + "/lines.json");
    REQUIRE(lines.exitCode == 0);
    x.inputs["centrelines"] = x.dir + "/lines.json";
    for (const auto& [name, path] : x.inputs) REQUIRE(fs::exists(path));
    const std::string fifo = x.dir + "/fifo", loop = x.dir + "/loop", empty = x.dir + "/empty.json",
                      noise = x.dir + "/noise.bin", toDir = x.dir + "/link_to_dir";
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    REQUIRE(symlink(loop.c_str(), loop.c_str()) == 0);
    REQUIRE(symlink(x.dir.c_str(), toDir.c_str()) == 0);
    std::ofstream{empty};
    {
      std::ofstream n(noise, std::ios::binary);
      std::mt19937 r(3);
      for (int i = 0; i < 4096; ++i) n.put(char(r() & 0xff));
    }
    x.specialPaths = {fifo, loop, empty, noise, toDir, x.dir, "/dev/zero", "/dev/null", x.dir + "/missing.json"};
    return x;
  }();
  return f;
}

// A mutated copy of an input file: JSON edited structurally or bytes flipped or truncated.
std::string mutateFile(const std::string& path, std::mt19937& rng, const std::string& dir, int n) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string ext = fs::path(path).extension().string();
  const std::string out = dir + "/mutant" + std::to_string(n) + (ext == ".gz" ? ".nii.gz" : ext);
  std::uniform_int_distribution<int> kind(0, 3);
  const int k = kind(rng);
  if (ext == ".json" && k <= 1) {
    nlohmann::json j = nlohmann::json::parse(bytes, nullptr, false);
    if (!j.is_discarded()) {
      // Walk to a random node and replace or delete it.
      nlohmann::json* node = &j;
      for (int depth = 0; depth < 4 && (node->is_object() || node->is_array()) && !node->empty(); ++depth) {
        auto it = node->begin();
        std::advance(it, std::uniform_int_distribution<size_t>(0, node->size() - 1)(rng));
        if (depth == 3 || rng() % 3 == 0) {
          if (k == 0 && node->is_object()) {
            node->erase(it.key());
          } else {
            const std::vector<nlohmann::json> odd = {nullptr, "x", nlohmann::json::array(), nlohmann::json::object(),
                                                     1e308, -1, 0, true, std::string(2000, 'z'),
                                                     nlohmann::json::array({1e300, -1e300, 0})};
            *it = odd[rng() % odd.size()];
          }
          break;
        }
        node = &*it;
      }
      std::ofstream(out) << j.dump();
      return out;
    }
  }
  if (!bytes.empty()) {
    if (k == 2) {
      bytes.resize(std::uniform_int_distribution<size_t>(0, bytes.size() - 1)(rng));
    } else {
      const int flips = 1 + int(rng() % 8);
      for (int i = 0; i < flips; ++i) bytes[rng() % bytes.size()] ^= char(1 << (rng() % 8));
    }
  }
  std::ofstream(out, std::ios::binary) << bytes;
  return out;
}

struct Case {
  std::string command;
  std::vector<std::string> args;
  std::string what;
};

Case mutate(const Seed& seed, const std::vector<Seed>& all, std::mt19937& rng, const std::string& outDir,
            const std::string& scratch, int n) {
  const Fixture& f = fixture();
  Case c{seed.command, {}, ""};
  for (const std::string& a : seed.args) {
    std::string v = a;
    if (v.rfind("{in:", 0) == 0) v = f.inputs.at(v.substr(4, v.size() - 5));
    const size_t o = v.find("{out}");
    if (o != std::string::npos) v.replace(o, 5, outDir);
    c.args.push_back(v);
  }
  const int mutations = 1 + int(rng() % 3);
  for (int m = 0; m < mutations; ++m) {
    if (c.args.empty()) break;
    // The tokens each operation can apply to.
    std::vector<size_t> values, inputs;
    for (size_t i = 0; i < c.args.size(); ++i) {
      if (c.args[i].rfind("--", 0) == 0) continue;
      values.push_back(i);
      std::error_code ec;
      if (c.args[i].rfind(outDir, 0) != 0 && fs::is_regular_file(c.args[i], ec)) inputs.push_back(i);
    }
    auto any = [&](const std::vector<size_t>& v) { return v[rng() % v.size()]; };
    const int op = int(rng() % 20);
    if (op < 5 && !values.empty()) {  // a value replaced by an edge value
      const size_t i = any(values);
      c.args[i] = kEdgeValues[rng() % kEdgeValues.size()];
      c.what += "edge value at " + std::to_string(i) + "; ";
    } else if (op < 7 && !values.empty()) {  // a number scaled into odd but parseable ranges
      const size_t i = any(values);
      char* end = nullptr;
      const double v = std::strtod(c.args[i].c_str(), &end);
      if (end && *end == '\0' && !c.args[i].empty()) {
        const double factors[] = {-1.0, 1e3, 1e-3, 0.0, 1e6, -1e-6, 2.0, 0.5};
        c.args[i] = std::to_string(v * factors[rng() % 8] + (v == 0.0 ? double(rng() % 1000) - 500.0 : 0.0));
        c.what += "scaled value at " + std::to_string(i) + "; ";
      }
    } else if (op < 10 && !inputs.empty()) {  // an input path replaced by a special file
      const size_t i = any(inputs);
      c.args[i] = f.specialPaths[rng() % f.specialPaths.size()];
      c.what += "special file at " + std::to_string(i) + "; ";
    } else if (op < 15 && !inputs.empty()) {  // an input file replaced by a mutated copy
      const size_t i = any(inputs);
      c.args[i] = mutateFile(c.args[i], rng, scratch, n * 8 + m);
      c.what += "mutated file at " + std::to_string(i) + "; ";
    } else if (op == 15) {  // a token dropped
      const size_t i = rng() % c.args.size();
      c.args.erase(c.args.begin() + long(i));
      c.what += "dropped " + std::to_string(i) + "; ";
    } else if (op == 16) {  // a token repeated
      const size_t i = rng() % c.args.size();
      c.args.insert(c.args.begin() + long(i), c.args[i]);
      c.what += "repeated " + std::to_string(i) + "; ";
    } else if (op <= 18) {  // an option borrowed from another subcommand, with an edge value
      const Seed& other = all[rng() % all.size()];
      std::vector<std::string> options;
      for (const std::string& a : other.args)
        if (a.rfind("--", 0) == 0 && !isOutputOption(a)) options.push_back(a);
      if (!options.empty()) {
        c.args.push_back(options[rng() % options.size()]);
        c.args.push_back(kEdgeValues[rng() % kEdgeValues.size()]);
        c.what += "borrowed option; ";
      }
    } else {  // two tokens swapped
      const size_t i = rng() % c.args.size(), j = rng() % c.args.size();
      std::swap(c.args[i], c.args[j]);
      c.what += "swapped " + std::to_string(i) + "," + std::to_string(j) + "; ";
    }
  }
  return c;
}

std::vector<std::string> filesUnder(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) files.push_back(it->path().string());
  return files;
}

void saveFailure(const Case& c, uint32_t seed, int execution, const std::string& why) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/angiofuse-cli-fuzz-failures";
  fs::create_directories(dir);
  nlohmann::json j;
  j["issue"] = 17;
  j["item"] = "cli-fuzz";
  j["what"] = why + " (seed " + std::to_string(seed) + ", execution " + std::to_string(execution) + ": " + c.what + ")";
  std::vector<std::string> args{c.command};
  args.insert(args.end(), c.args.begin(), c.args.end());
  j["args"] = args;
  std::ofstream(dir + "/case_" + std::to_string(seed) + "_" + std::to_string(execution) + ".json") << j.dump(2) << "\n";
}

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  try {
    return std::stoi(v);
  } catch (...) {
    return fallback;
  }
}

}  // namespace

TEST_CASE("cli fuzz: mutated invocations of every subcommand end cleanly", "[cli-fuzz]") {
  const int executions = envInt("AF_CLI_FUZZ_EXECUTIONS", 60);
  const uint32_t seedValue = uint32_t(envInt("AF_CLI_FUZZ_SEED", 1));
  std::mt19937 rng(seedValue);
  const std::vector<Seed> all = seeds();
  std::vector<int> weights;
  for (const Seed& s : all) weights.push_back(s.weight);
  std::discrete_distribution<size_t> pick(weights.begin(), weights.end());
  const std::string scratch = test::makeTempDir("cli-fuzz-scratch");
  int failures = 0;
  std::map<int, int> exits;
  double slowest = 0.0;
  for (int e = 0; e < executions; ++e) {
    const Seed& seed = all[pick(rng)];
    const std::string outDir = scratch + "/out" + std::to_string(e);
    fs::create_directories(outDir);
    const Case c = mutate(seed, all, rng, outDir, scratch, e);
    std::vector<std::string> argv{c.command};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const test::ArgvResult r = test::runArgv(test::cliPath(), argv, 90.0);
    slowest = std::max(slowest, r.seconds);
    exits[r.exitCode]++;
    std::string why;
    if (r.timedOut) why = "did not finish within 90 s";
    else if (r.exitCode >= 128) why = "ended by signal " + std::to_string(r.exitCode - 128);
    else if (r.err.find("internal error") != std::string::npos) why = "internal error: " + r.err;
    else if (r.exitCode != 0 && r.err.empty()) why = "failed without a message";
    else if (r.exitCode != 0 && !filesUnder(outDir).empty()) why = "failed but left " + filesUnder(outDir).front();
    if (!why.empty()) {
      ++failures;
      std::string line;
      for (const std::string& a : argv) line += "'" + a + "' ";
      UNSCOPED_INFO("execution " << e << " (seed " << seedValue << "): " << why << "\n  angiofuse " << line << "\n  "
                                 << c.what);
      saveFailure(c, seedValue, e, why);
    }
    fs::remove_all(outDir);
  }
  std::string histogram;
  for (const auto& [code, count] : exits) histogram += " " + std::to_string(code) + ": " + std::to_string(count) + ";";
  WARN("cli fuzz: " << executions << " executions (seed " << seedValue << "), exit codes" << histogram << " slowest "
                    << slowest << " s (CLI11 refuses options with 105-109, commands with 1-3)");
  CHECK(failures == 0);
}

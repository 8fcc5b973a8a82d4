// End to end through the angiofuse command line: every subcommand's JSON contract on small
// inputs, bad input giving a clear message and a non-zero exit, and the fused image of the demo
// scene against its golden image.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "golden/cli_runner.h"
#include "io/image_io.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;

namespace {
void requireOk(const test::CliResult& r) {
  INFO("stderr: " << r.err);
  REQUIRE(r.exitCode == 0);
  REQUIRE(r.json().is_object());
}
void requireFailure(const test::CliResult& r, const std::string& fragment) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  CHECK(r.exitCode != 0);
  CHECK(r.exitCode < 128);  // an error exit, not a crash
  CHECK(r.err.find(fragment) != std::string::npos);
}
}  // namespace

TEST_CASE("cli: phantom, info, segment, carm and drr produce their JSON contracts", "[golden][cli]") {
  const std::string dir = test::makeTempDir("golden-cli");
  auto phantom = test::runCli("phantom --kind angio --size 64 --out " + dir + "/angio.nii.gz --mask " + dir + "/mask.nii.gz");
  requireOk(phantom);
  auto info = test::runCli("info --in " + dir + "/angio.nii.gz");
  requireOk(info);
  CHECK(info.json()["dims"] == nlohmann::json::array({64, 64, 64}));
  CHECK(info.json()["voxel_type"] == "uint16");

  auto ct = test::runCli("phantom --kind ct --size 64 --out " + dir + "/ct.nii.gz");
  requireOk(ct);
  CHECK(test::runCli("info --in " + dir + "/ct.nii.gz").json()["voxel_type"] == "int16");

  auto segment = test::runCli("segment --in " + dir + "/angio.nii.gz --out " + dir + "/vessels.ply --lower 1450 --upper 2000");
  requireOk(segment);
  const auto s = segment.json();
  for (const char* key : {"lower", "upper", "vessel_voxels", "triangles", "vertices", "watertight", "milliseconds"})
    CHECK(s.contains(key));
  CHECK(s["watertight"] == true);
  CHECK(fs::file_size(dir + "/vessels.ply") > 1000);

  auto carm = test::runCli("carm --primary 0 --secondary 0 --sid 1200 --sod 800 --detector-px 101 101 --pixel-mm 0.5 --point 0 0 0 --point 10 0 0");
  requireOk(carm);
  const auto c = carm.json();
  REQUIRE(c["points_px"].size() == 2);
  CHECK(c["points_px"][0][0].get<double>() == Approx(50.0));
  // +x (patient right) maps to decreasing u at 0/0: 10 mm * SID/SOD / pitch = 30 px.
  CHECK(c["points_px"][1][0].get<double>() == Approx(50.0 - 30.0));
  CHECK(c.contains("view"));
  CHECK(c.contains("projection"));

  std::ofstream(dir + "/pose.json") << R"({"primary_deg": 20, "secondary_deg": 5, "sid_mm": 1200, "sod_mm": 800,
                                          "detector_px": [96, 96], "pixel_mm": 3.0})";
  auto drr = test::runCli("drr --in " + dir + "/ct.nii.gz --carm " + dir + "/pose.json --out " + dir + "/drr.png");
  requireOk(drr);
  CHECK(fs::exists(dir + "/drr.png"));
}

TEST_CASE("cli: register with the symmetric metric and the polish brings a volume back onto itself", "[golden][cli]") {
  const std::string dir = test::makeTempDir("golden-register");
  requireOk(test::runCli("phantom --kind ct --size 32 --out " + dir + "/ct.nii.gz"));
  // Start 2 degrees about z and (3, -2, 1) mm away from the truth (the identity).
  std::ofstream(dir + "/init.json") << R"({"moving_from_fixed": [[0.99939083, -0.0348995, 0, 3], [0.0348995, 0.99939083, 0, -2],
                                           [0, 0, 1, 1], [0, 0, 0, 1]]})";
  auto r = test::runCli("register --fixed " + dir + "/ct.nii.gz --moving " + dir + "/ct.nii.gz --out " + dir +
                        "/t.json --init " + dir + "/init.json --prealign none --bins 32 --backend cpu --symmetric --polish");
  requireOk(r);
  const auto j = r.json();
  CHECK(j["symmetric"] == true);
  CHECK(j["polish"] == true);
  CHECK(j["converged"] == true);
  CHECK(j["levels"].back()["polish"].get<std::string>().rfind("applied", 0) == 0);
  CHECK(j["rotation_deg"].get<double>() < 1e-3);
  for (int row = 0; row < 3; ++row) CHECK(std::abs(j["moving_from_fixed"][row][3].get<double>()) < 5e-3);
  CHECK(fs::exists(dir + "/t.json"));
}

TEST_CASE("cli: bad input gets a message naming the problem and a non-zero exit", "[golden][cli]") {
  const std::string dir = test::makeTempDir("golden-bad");
  requireFailure(test::runCli("info --in " + dir + "/missing.nii.gz"), "missing.nii.gz");
  std::ofstream(dir + "/garbage.nii") << "this is not a NIfTI header";
  requireFailure(test::runCli("info --in " + dir + "/garbage.nii"), "garbage.nii");
  requireFailure(test::runCli("carm --primary 0 --secondary 0 --sid 800 --sod 900 --detector-px 10 10 --pixel-mm 1"), "sod");
  requireFailure(test::runCli("carm --primary nan --secondary 0 --sid 1200 --sod 800 --detector-px 10 10 --pixel-mm 1"), "primary");
  requireFailure(test::runCli("carm --primary 0 --secondary 0 --sid 1200 --sod 800 --detector-px 10 10 --pixel-mm 0"), "pixel");
  requireFailure(test::runCli("phantom --kind bone --out " + dir + "/x.nii.gz"), "kind");
  requireFailure(test::runCli("phantom --kind ct --size 3 --out " + dir + "/x.nii.gz"), "size");
  CHECK_FALSE(fs::exists(dir + "/x.nii.gz"));
  std::ofstream(dir + "/scene.json") << R"({"carm": {"primary_deg": 0}})";
  requireFailure(test::runCli("render --scene " + dir + "/scene.json --out " + dir + "/out.png"), "scene");
  std::ofstream(dir + "/scene2.json") << R"({"carm": {"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200, "sod_mm": 800,
      "detector_px": [64, 64], "pixel_mm": 1}, "mesh": {"file": "nothere.ply"}})";
  requireFailure(test::runCli("render --scene " + dir + "/scene2.json --out " + dir + "/out.png"), "nothere.ply");
  CHECK_FALSE(fs::exists(dir + "/out.png"));
  requireFailure(test::runCli("no-such-command"), "no-such-command");
}

TEST_CASE("cli: the demo runs the whole chain and its fused scene matches the golden image", "[golden][demo]") {
  const std::string dir = test::makeTempDir("golden-demo");
  auto demo = test::runCli("demo --size small --frames 4 --out " + dir);
  requireOk(demo);
  const auto d = demo.json();
  CHECK(d["registration"]["converged"] == true);
  CHECK(d["registration"]["mean_tre_mm"].get<double>() < 0.5);
  CHECK(d["segmentation"]["triangles"].get<int>() > 1000);
  CHECK(d["fused_run"]["frames"] == 4);
  for (const char* f : {"angio.nii.gz", "ct.nii.gz", "vessels.ply", "mip_ap.png", "fused/frame_000.png", "fused/frame_003.png",
                        "region_background.png", "region_vessel.png", "region_slab.png", "timing.json", "scene.json"})
    CHECK(fs::exists(dir + "/" + f));

  auto render = test::runCli("render --scene " + dir + "/scene.json --out " + dir + "/rendered.png");
  requireOk(render);
  const auto r = render.json();
  CHECK(r["region_pixels"]["vessel"].get<int>() > 0);
  CHECK(r["region_pixels"]["slab"].get<int>() > 0);

  const std::string golden = test::testDataDir() + "/../golden/data/demo_small_scene.png";
  if (std::getenv("AF_UPDATE_GOLDEN")) fs::copy_file(dir + "/rendered.png", golden, fs::copy_options::overwrite_existing);
  auto expected = io::readImage(golden);
  auto actual = io::readImage(dir + "/rendered.png");
  REQUIRE(expected.ok());
  REQUIRE(actual.ok());
  REQUIRE(expected->pixels.size() == actual->pixels.size());
  double sum = 0.0;
  size_t large = 0;
  for (size_t i = 0; i < expected->pixels.size(); ++i) {
    const double e = std::abs(double(expected->pixels[i]) - actual->pixels[i]);
    sum += e;
    large += e > 0.1;
  }
  // Per-image tolerance: lavapipe reproduces the image exactly; another driver may differ in
  // rasterization at edges and filter precision, so allow 1% mean and 1% of samples off by 0.1.
  CHECK(sum / double(expected->pixels.size()) < 0.01);
  CHECK(double(large) / double(expected->pixels.size()) < 0.01);
}

TEST_CASE("cli: info reads every file of ../shared/data", "[golden][shared-data]") {
  AF_REQUIRE_SHARED_DATA();
  struct Expect { const char* name; std::vector<int> dims; };
  const Expect files[] = {{"avm_angio.nii.gz", {337, 319, 154}}, {"stroke_T1.nii.gz", {124, 160, 140}},
                          {"stroke_T2.nii.gz", {124, 160, 140}}, {"stroke_FLAIR.nii.gz", {124, 160, 140}},
                          {"head_mr.nii.gz", {160, 232, 160}}, {"dicom_mr_series", {640, 640, 44}}};
  for (const Expect& e : files) {
    auto r = test::runCli("info --in " + test::sharedDataFile(e.name));
    INFO(e.name << ": " << r.err);
    REQUIRE(r.exitCode == 0);
    CHECK(r.json()["dims"] == nlohmann::json(e.dims));
  }
}

TEST_CASE("trace: an injected Vulkan fault mid-session is reported and leaves no trace.json", "[golden][trace][faults]") {
  for (const std::string fault : {"device_lost", "out_of_device_memory", "out_of_host_memory"}) {
    const std::string dir = test::makeTempDir("trace-fault-" + fault);
    const test::CliResult r = test::runProgram(test::tracePath(), "--out " + dir + " --size small --width 64 --height 64 --frames 3 "
                                               "--inject-fault-after 25 --inject-fault " + fault);
    INFO(fault << ": " << r.err);
    CHECK(r.exitCode == 1);
    CHECK(r.err.find("angiofuse-trace: error: fusion frame failed") != std::string::npos);
    CHECK(r.err.find(fault == "device_lost" ? "VK_ERROR_DEVICE_LOST"
                                            : (fault == "out_of_device_memory" ? "VK_ERROR_OUT_OF_DEVICE_MEMORY"
                                                                               : "VK_ERROR_OUT_OF_HOST_MEMORY")) != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/trace.json"));
  }
}

TEST_CASE("trace: a short soak judges every frame after the warm-up cycle and reports memory", "[golden][trace]") {
  const std::string dir = test::makeTempDir("trace-soak");
  // 0.5 min at 30 fps: 900 frames, the first 600 (one 20 s script cycle) are the warm-up.
  const test::CliResult r =
      test::runProgram(test::tracePath(), "--out " + dir + " --size small --width 64 --height 64 --fps 30 --soak-minutes 0.5");
  INFO(r.err);
  CHECK((r.exitCode == 0 || r.exitCode == 3));  // 3: ran, but a timing or memory criterion failed
  const nlohmann::json j = r.json();
  REQUIRE(j.is_object());
  CHECK(j["frames"] == 900);
  CHECK(j["warm_up_frames"] == 600);
  int judged = 0;
  for (const char* category : {"fluoro_only", "moving", "still"}) {
    REQUIRE(j["categories"].contains(category));
    judged += j["categories"][category]["frames"].get<int>();
  }
  CHECK(judged == 300);
  CHECK(j["rss_mib"]["after_warm_up"].get<double>() > 0.0);
  CHECK(j["memory_flat"].is_boolean());
  // The exit status is the verdict: 0 exactly when both criteria hold.
  CHECK((r.exitCode == 0) == (j["memory_flat"].get<bool>() && j["no_frame_over_3x_median"].get<bool>()));
  CHECK(fs::exists(dir + "/soak.csv"));
  CHECK(fs::exists(dir + "/soak.json"));
  CHECK(j["paced"] == false);
}

TEST_CASE("trace: a paced soak starts each frame at its session time and times it in CPU time too", "[golden][trace]") {
  const std::string dir = test::makeTempDir("trace-soak-paced");
  const test::CliResult r = test::runProgram(
      test::tracePath(), "--out " + dir + " --size small --width 64 --height 64 --fps 30 --soak-minutes 0.5 --soak-paced");
  INFO(r.err);
  CHECK((r.exitCode == 0 || r.exitCode == 3));
  const nlohmann::json j = r.json();
  REQUIRE(j.is_object());
  CHECK(j["paced"] == true);
  // Frame 899 may not start before 899 / 30 s of session time.
  CHECK(j["wall_seconds"].get<double>() >= 899.0 / 30.0);
  CHECK(j["late_starts"].get<long>() >= 0);
  for (const char* category : {"fluoro_only", "moving", "still"}) {
    const nlohmann::json& c = j["categories"][category];
    REQUIRE(c["process_cpu"].is_object());
    CHECK(c["process_cpu"]["p50_ms"].get<double>() > 0.0);
    CHECK(c["frames_over_3x_median_in_wall_time_only"].get<long>() <= c["frames_over_3x_median"].get<long>());
  }
  // Every frame of the CSV carries its CPU time in the last column.
  std::ifstream csv(dir + "/soak.csv");
  std::string line;
  REQUIRE(std::getline(csv, line));
  CHECK(line.substr(line.rfind(',') + 1) == "process_cpu_ms");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    CHECK(std::stod(line.substr(line.rfind(',') + 1)) >= 0.0);
  }
  CHECK(rows == 900);
}

namespace {
// The viewer needs a display: Xvfb (tools/install-deps.sh installs it) provides one in tests.
bool haveXvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }
// xvfb-run's own temporary folder for the X authority file is removed while the server still
// runs, and that rm failed once under load ("problem while cleaning up temporary directory",
// exit 5 after the viewer's own exit 1); with -f the file lives in the test's folder instead
// and xvfb-run removes nothing.
std::string underXvfb() {
  const std::string authFile = test::makeTempDir("xvfb") + "/Xauthority";
  std::ofstream{authFile};
  return "xvfb-run -a -f " + authFile + " -s '-screen 0 1024x768x24' " + test::viewerPath();
}
}  // namespace

TEST_CASE("viewer: without a display it says so and exits non-zero", "[golden][viewer]") {
  const test::CliResult r = test::runProgram("env -u DISPLAY -u WAYLAND_DISPLAY " + test::viewerPath(), "--frames 5 --width 64 --height 64");
  INFO(r.err);
  CHECK(r.exitCode == 1);
  CHECK(r.err.find("angiofuse-viewer: error: no display") != std::string::npos);
}

TEST_CASE("viewer: a scripted window session renders every frame kind, validation-clean", "[golden][viewer]") {
  if (!haveXvfb()) {
    WARN("SKIPPED: xvfb-run is not installed (tools/install-deps.sh installs xvfb); the viewer's window is untested");
    return;
  }
  const test::CliResult r = test::runProgram(underXvfb(), "--frames 60 --width 128 --height 128 --validation");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json j = r.json();
  REQUIRE(j.is_object());
  CHECK(j["frames"] == 60);
  CHECK(j["validation"] == true);
  int total = 0;
  for (const char* category : {"fluoro_only", "moving", "still"}) {
    REQUIRE(j.contains(category));
    CHECK(j[category]["frames"].get<int>() > 0);
    total += j[category]["frames"].get<int>();
  }
  CHECK(total == 60);
}

TEST_CASE("viewer: an injected Vulkan fault stops it with the error named", "[golden][viewer][faults]") {
  if (!haveXvfb()) {
    WARN("SKIPPED: xvfb-run is not installed (tools/install-deps.sh installs xvfb)");
    return;
  }
  for (const std::string fault : {"device_lost", "out_of_device_memory"}) {
    const test::CliResult r = test::runProgram(underXvfb(), "--frames 60 --width 64 --height 64 --validation "
                                                            "--inject-fault-after 30 --inject-fault " + fault);
    INFO(fault << ": " << r.err);
    CHECK(r.exitCode == 1);
    CHECK(r.err.find("angiofuse-viewer: error:") != std::string::npos);
    CHECK(r.err.find(fault == "device_lost" ? "VK_ERROR_DEVICE_LOST" : "VK_ERROR_OUT_OF_DEVICE_MEMORY") != std::string::npos);
    CHECK(r.err.find("validation error") == std::string::npos);  // nothing leaked or misused on the way out
  }
}

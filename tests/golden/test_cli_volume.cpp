// End to end through `angiofuse vr` and `angiofuse mpr`: every mode and method writes its image
// and JSON summary, --frames reports percentiles, --reference renders on the CPU, and bad input
// (unknown mode, bad transfer functions, NaN or zero-size cameras, bad steps, unsupported
// combinations) is refused with a message naming the problem and no image left behind.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "golden/cli_runner.h"
#include "io/image_io.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;

namespace {

const std::string& phantom() {
  static const std::string path = [] {
    const std::string dir = test::makeTempDir("golden-vr");
    const auto r = test::runCli("phantom --kind angio --size 48 --out " + dir + "/angio.nii.gz");
    REQUIRE(r.exitCode == 0);
    return dir + "/angio.nii.gz";
  }();
  return path;
}

test::CliResult vr(const std::string& args) { return test::runCli("vr --in " + phantom() + " " + args); }

void requireRefused(const test::CliResult& r, const std::string& fragment, const std::string& out) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  CHECK(r.exitCode != 0);
  CHECK(r.exitCode < 128);
  CHECK(r.err.find(fragment) != std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

}  // namespace

TEST_CASE("cli: vr renders every mode and method with its JSON summary", "[golden][cli][vr]") {
  const std::string dir = test::makeTempDir("golden-vr-out");
  for (const std::string mode : {"dvr", "mip", "minip", "xray", "xraysum", "cvp", "iso"}) {
    const std::string out = dir + "/" + mode + ".png";
    const auto r = vr("--mode " + mode + " --width 48 --height 40 --out " + out);
    INFO(mode << ": " << r.err);
    REQUIRE(r.exitCode == 0);
    const auto j = r.json();
    CHECK(j["mode"] == mode);
    CHECK(j["method"] == "raycast");
    CHECK(j["width"] == 48);
    CHECK(j["samples_taken"].get<double>() > 0);
    CHECK(j.contains("gpu_ms"));
    CHECK(j.contains("device"));
    const Image image = io::readImage(out).value();
    CHECK(image.width == 48);
    CHECK(image.height == 40);
  }
  const auto sliced = vr("--method slicing --classification preintegrated --shading --width 40 --height 40 --out " + dir + "/s.png");
  INFO(sliced.err);
  REQUIRE(sliced.exitCode == 0);
  CHECK(sliced.json()["slices_drawn"].get<int>() > 10);

  const auto frames = vr("--frames 3 --width 32 --height 32 --out " + dir + "/f.png");
  REQUIRE(frames.exitCode == 0);
  CHECK(frames.json()["frames"] == 3);
  CHECK(frames.json()["p50_ms"].get<double>() > 0.0);
  CHECK(frames.json()["p95_ms"].get<double>() >= frames.json()["p50_ms"].get<double>());

  const auto reference = vr("--reference --step-mm 0.2 --width 24 --height 24 --out " + dir + "/r.png");
  INFO(reference.err);
  REQUIRE(reference.exitCode == 0);
  CHECK(reference.json()["method"] == "reference");
  CHECK(reference.json()["samples_taken"].get<double>() > 0);

  // A preset by name and a transfer-function file in both forms.
  {
    std::ofstream tf(dir + "/tf.json");
    tf << R"({"units": "physical", "points": [{"value": 0, "rgb": [0, 0, 0], "extinction_per_mm": 0},
              {"value": 3000, "rgb": [1, 0.5, 0.2], "extinction_per_mm": 1.0}],
              "gradient_opacity": [{"gradient_per_mm": 0, "factor": 0.2}, {"gradient_per_mm": 50, "factor": 1}]})";
  }
  CHECK(vr("--tf " + dir + "/tf.json --width 24 --height 24 --out " + dir + "/t.png").exitCode == 0);
  CHECK(vr("--tf bone --width 24 --height 24 --out " + dir + "/b.png").exitCode == 0);
  // The preset's measured defaults where no step or classification is given (3dra, the auto
  // preset: post-classification at 0.7 mm), and none where both are.
  {
    const auto d = vr("--width 24 --height 24 --out " + dir + "/d.png");
    REQUIRE(d.exitCode == 0);
    CHECK(d.json()["step_mm"] == 0.7);
    CHECK(d.json()["classification"] == "post");
    CHECK(d.json()["defaults"].get<std::string>().find("preset auto: step_mm 0.7, classification post") != std::string::npos);
    const auto given = vr("--step-mm 0.5 --classification preintegrated --width 24 --height 24 --out " + dir + "/g.png");
    REQUIRE(given.exitCode == 0);
    CHECK(given.json()["step_mm"] == 0.5);
    CHECK(given.json()["classification"] == "preintegrated");
    CHECK_FALSE(given.json().contains("defaults"));
  }
  // A 2-D function of widgets alone, on the GPU and by the reference.
  {
    std::ofstream tf(dir + "/widgets.json");
    tf << R"({"units": "physical", "widgets": [{"kind": "triangle", "value": 1500, "half_width": 1000,
              "gradient_per_mm": [0, 2000], "rgb": [1, 0.8, 0.2], "extinction_per_mm": 1.0}]})";
  }
  for (const char* how : {"", "--reference --step-mm 0.5 "}) {
    const auto w = vr(std::string(how) + "--tf " + dir + "/widgets.json --width 24 --height 24 --out " + dir + "/w.png");
    INFO(w.err);
    CHECK(w.exitCode == 0);
  }
}

TEST_CASE("cli: vr refuses bad input with a message and writes nothing", "[golden][cli][vr]") {
  const std::string dir = test::makeTempDir("golden-vr-bad");
  const std::string out = dir + "/x.png";
  requireRefused(vr("--mode glow --out " + out), "--mode", out);
  requireRefused(vr("--step-mm 0 --out " + out), "--step-mm", out);
  requireRefused(vr("--step-mm nan --out " + out), "--step-mm", out);
  requireRefused(vr("--width 0 --out " + out), "--width", out);
  requireRefused(vr("--azimuth-deg nan --out " + out), "--azimuth-deg", out);
  requireRefused(vr("--tf no_such_preset --out " + out), "unknown transfer-function preset", out);
  requireRefused(vr("--tf " + dir + "/missing.json --out " + out), "missing.json", out);
  {
    std::ofstream(dir + "/empty.json") << "[]";
    std::ofstream(dir + "/unsorted.json") << R"([{"value": 10, "extinction_per_mm": 1}, {"value": 5, "extinction_per_mm": 1}])";
    std::ofstream(dir + "/unknown_key.json") << R"([{"value": 0, "opacity": 1}, {"value": 5}])";
    std::ofstream(dir + "/negative.json") << R"([{"value": 0, "extinction_per_mm": -1}, {"value": 5}])";
  }
  requireRefused(vr("--tf " + dir + "/empty.json --out " + out), "at least 2 points", out);
  requireRefused(vr("--tf " + dir + "/unsorted.json --out " + out), "increase", out);
  requireRefused(vr("--tf " + dir + "/unknown_key.json --out " + out), "opacity", out);
  requireRefused(vr("--tf " + dir + "/negative.json --out " + out), "extinction", out);
  std::ofstream(dir + "/bad_widget.json") << R"({"widgets": [{"kind": "box", "value": [5, 1], "gradient_per_mm": [0, 1],
                                                  "rgb": [1, 1, 1], "extinction_per_mm": 1}]})";
  requireRefused(vr("--tf " + dir + "/bad_widget.json --out " + out), "widget 0", out);
  std::ofstream(dir + "/widget.json") << R"({"widgets": [{"kind": "box", "value": [1, 5], "gradient_per_mm": [0, 1],
                                              "rgb": [1, 1, 1], "extinction_per_mm": 1}]})";
  requireRefused(vr("--tf " + dir + "/widget.json --classification preintegrated --out " + out), "post-classification", out);
  requireRefused(vr("--classification pre --interpolation cubic --out " + out), "pre-classification", out);
  requireRefused(vr("--method slicing --mode mip --out " + out), "slicing", out);
  requireRefused(vr("--reference --frames 2 --out " + out), "--reference", out);
  requireRefused(vr("--window 5 5 --mode mip --out " + out), "--window", out);
}

TEST_CASE("cli: mpr writes the three planes through one cursor with their geometry", "[golden][cli][mpr]") {
  const std::string dir = test::makeTempDir("golden-mpr");
  const auto r = test::runCli("mpr --in " + phantom() + " --plane all --pixel-mm 2 --width 40 --height 30 --out " + dir + "/m.png");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto j = r.json();
  REQUIRE(j["planes"].size() == 3);
  for (const auto& p : j["planes"]) {
    CHECK(fs::exists(p["out"].get<std::string>()));
    CHECK(p["pixel_mm"].get<double>() == Approx(2.0));
    CHECK(p["cursor_px"][0].get<double>() == Approx(19.5));
    CHECK(p["cursor_px"][1].get<double>() == Approx(14.5));
  }
  CHECK(j["planes"][0]["du_mm"][0].get<double>() == Approx(-2.0));  // axial: image right = patient left
  const auto thick = test::runCli("mpr --in " + phantom() + " --plane coronal --thickness-mm 10 --slab minip --out " + dir + "/t.png");
  REQUIRE(thick.exitCode == 0);
  CHECK(thick.json()["slab"] == "minip");
  const auto oblique = test::runCli("mpr --in " + phantom() + " --plane oblique --out " + dir + "/o.png");
  CHECK(oblique.exitCode != 0);
  CHECK(oblique.err.find("--normal") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/o.png"));
}

TEST_CASE("cli: a scene's volume view renders what vr renders from the same description", "[golden][cli][vr]") {
  const std::string dir = test::makeTempDir("golden-volume-view");
  struct Pair {
    std::string render, flags;
  };
  const std::vector<Pair> pairs = {
      {R"({"mode": "mip"})", "--mode mip"},
      {R"({"mode": "dvr", "tf": "3dra", "classification": "preintegrated", "step_mm": 0.8, "shading": true})",
       "--tf 3dra --classification preintegrated --step-mm 0.8 --shading"},
      {R"({"mode": "iso", "interpolation": "cubic"})", "--mode iso --interpolation cubic"},
  };
  int n = 0;
  for (const Pair& p : pairs) {
    const std::string scenePath = dir + "/scene" + std::to_string(n) + ".json";
    std::ofstream(scenePath) << R"({"carm": {"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200, "sod_mm": 800,
        "detector_px": [64, 64], "pixel_mm": 0.8},
      "volume_view": {"file": ")" << phantom() << R"(", "width": 40, "height": 32,
        "camera": {"orbit": {"azimuth_deg": 30, "elevation_deg": 15}}, "render": )" << p.render << "}}";
    const std::string a = dir + "/scene" + std::to_string(n) + ".png", b = dir + "/vr" + std::to_string(n) + ".png";
    const auto viaScene = test::runCli("render --scene " + scenePath + " --view volume --out " + a);
    INFO(p.render << "\n" << viaScene.err);
    REQUIRE(viaScene.exitCode == 0);
    CHECK(viaScene.json()["view"] == "volume");
    REQUIRE(vr(p.flags + " --azimuth-deg 30 --elevation-deg 15 --width 40 --height 32 --out " + b).exitCode == 0);
    const Image ia = io::readImage(a).value(), ib = io::readImage(b).value();
    REQUIRE(ia.width == ib.width);
    REQUIRE(ia.height == ib.height);
    CHECK(ia.pixels == ib.pixels);
    ++n;
  }
  // A scene without a volume view, and a volume view that cannot be resolved, are refused.
  std::ofstream(dir + "/plain.json") << R"({"carm": {"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200,
      "sod_mm": 800, "detector_px": [64, 64], "pixel_mm": 0.8}})";
  requireRefused(test::runCli("render --scene " + dir + "/plain.json --view volume --out " + dir + "/x.png"),
                 "volume_view", dir + "/x.png");
  std::ofstream(dir + "/badtf.json") << R"({"carm": {"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200,
      "sod_mm": 800, "detector_px": [64, 64], "pixel_mm": 0.8},
      "volume_view": {"file": ")" << phantom() << R"(", "render": {"tf": "rainbow"}}})";
  requireRefused(test::runCli("render --scene " + dir + "/badtf.json --view volume --out " + dir + "/y.png"), "rainbow",
                 dir + "/y.png");
}

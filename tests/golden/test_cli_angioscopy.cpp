// End to end through `angiofuse endoscope` and `angiofuse pick` on an analytic tube (radius 2.5
// mm along x, support/tube_volume.h) written as NIfTI: the endoscopic view from the axis shows the
// lumen transparent down the tube and the wall opaque around it; stereo, --frames with zoom
// rendering, the high-quality region and the CPU reference write their images and summaries; a
// pick across the lumen finds the wall, a ruler measures the diameter, a ray down the lumen
// misses; bad input is refused with a message naming it and no image left behind.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "golden/cli_runner.h"
#include "io/image_io.h"
#include "io/nifti_writer.h"
#include "support/test_paths.h"
#include "support/tube_volume.h"

using namespace af;
namespace fs = std::filesystem;

namespace {

const std::string& tube() {
  static const std::string path = [] {
    const std::string dir = test::makeTempDir("golden-angioscopy");
    REQUIRE(io::writeNifti(test::makeTubeVolume({}), dir + "/tube.nii.gz").ok());
    return dir + "/tube.nii.gz";
  }();
  return path;
}

const std::string kOnAxis = " --eye -15 0 0 --dir 1 0 0 --up 0 0 1 ";

test::CliResult endoscope(const std::string& args) { return test::runCli("endoscope --in " + tube() + kOnAxis + args); }

void requireRefused(const test::CliResult& r, const std::string& fragment, const std::string& out = "") {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  CHECK(r.exitCode != 0);
  CHECK(r.exitCode < 128);
  CHECK(r.err.find(fragment) != std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
  if (!out.empty()) CHECK_FALSE(fs::exists(out));
}

double grey(const Image& im, int x, int y) { return (im.at(x, y, 0) + im.at(x, y, 1) + im.at(x, y, 2)) / 3.0; }

}  // namespace

TEST_CASE("cli: endoscope renders the lumen transparent and the wall opaque", "[golden][cli][angioscopy]") {
  const std::string dir = test::makeTempDir("golden-endoscope");
  const auto r = endoscope("--fov-deg 90 --width 48 --height 40 --out " + dir + "/view.png");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto j = r.json();
  CHECK(j["tf"] == "angioscopy");
  CHECK(j["adaptive"] == false);  // ray casting: uniform by default (bench_angioscopy)
  CHECK(j["width"] == 48);
  CHECK(j["samples_taken"].get<double>() > 0);
  const Image image = io::readImage(dir + "/view.png").value();
  REQUIRE(image.width == 48);
  REQUIRE(image.height == 40);
  // Down the axis the ray leaves through the tube's open end: background (black); off axis
  // it meets the wall: lit.
  CHECK(grey(image, 24, 20) < 0.05);
  CHECK(grey(image, 2, 20) > 0.2);
  CHECK(grey(image, 24, 1) > 0.2);
}

TEST_CASE("cli: endoscope stereo, frames with zoom rendering, the high-quality region, the reference",
          "[golden][cli][angioscopy]") {
  const std::string dir = test::makeTempDir("golden-endoscope-modes");
  const auto sbs = endoscope("--width 32 --height 24 --stereo sbs --out " + dir + "/sbs.png");
  REQUIRE(sbs.exitCode == 0);
  CHECK(sbs.json()["width"] == 64);
  CHECK(io::readImage(dir + "/sbs.png").value().width == 64);
  const auto ana = endoscope("--width 32 --height 24 --stereo anaglyph --eye-separation-mm 0.5 --out " + dir + "/ana.png");
  REQUIRE(ana.exitCode == 0);
  CHECK(ana.json()["stereo"] == "anaglyph");
  const auto moving = endoscope("--width 64 --height 64 --frames 6 --interactive --target-fps 200 --out " + dir + "/m.png");
  INFO(moving.err);
  REQUIRE(moving.exitCode == 0);
  const auto mj = moving.json();
  CHECK(mj["frames"] == 6);
  CHECK(mj.contains("p50_ms"));
  CHECK(mj.contains("p95_ms"));
  CHECK(mj.contains("still_ms"));
  CHECK(mj["mean_scale"].get<double>() < 1.0);  // 200 fps is out of reach: it zoomed
  const auto hq = endoscope("--width 40 --height 40 --hq-region 10 10 20 20 --out " + dir + "/hq.png");
  REQUIRE(hq.exitCode == 0);
  CHECK(hq.json()["hq_region"][2] == 20);
  const auto ref = endoscope("--width 16 --height 16 --reference --out " + dir + "/ref.png");
  REQUIRE(ref.exitCode == 0);
  CHECK(ref.json()["method"] == "reference");
  const auto sliced = endoscope("--width 24 --height 24 --method slicing --out " + dir + "/sl.png");
  REQUIRE(sliced.exitCode == 0);
  CHECK(sliced.json()["method"] == "slicing");
  CHECK(sliced.json()["adaptive"] == true);  // slicing: adaptive by default
  const auto adaptive = endoscope("--width 24 --height 24 --sampling adaptive --out " + dir + "/ad.png");
  REQUIRE(adaptive.exitCode == 0);
  CHECK(adaptive.json()["adaptive"] == true);
}

TEST_CASE("cli: pick finds the wall, a ruler measures the lumen, a ray down the lumen misses", "[golden][cli][angioscopy]") {
  const auto across = test::runCli("pick --in " + tube() + " --eye 0 0 0 --dir 0 1 0 --opacity-threshold 0.3 --ruler-dir 0 -1 0");
  INFO(across.err);
  REQUIRE(across.exitCode == 0);
  const auto j = across.json();
  CHECK(j["hit"] == true);
  CHECK(std::abs(j["point_mm"][1].get<double>() - 2.5) < 0.25);  // half a voxel
  CHECK(j["distance_mm"].get<double>() == Approx(j["point_mm"][1].get<double>()));
  CHECK(j["ruler"]["length_mm"].get<double>() == Approx(5.0).epsilon(0.05));
  const auto down = test::runCli("pick --in " + tube() + kOnAxis + "--opacity-threshold 0.3");
  REQUIRE(down.exitCode == 0);
  CHECK(down.json()["hit"] == false);
}

TEST_CASE("cli: endoscope and pick refuse bad input", "[golden][cli][angioscopy]") {
  const std::string dir = test::makeTempDir("golden-endoscope-bad");
  const std::string out = dir + "/never.png";
  const std::string in = "endoscope --in " + tube() + " --out " + out;
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 0 0 0"), "direction", out);
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 0 0 1 --up 0 0 2"), "parallel", out);
  requireRefused(test::runCli(in + " --eye 0 0 1e9 --dir 0 0 1"), "--eye", out);
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 1 0 0 --width 32 --height 32 --hq-region 20 20 20 20"), "--hq-region", out);
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 1 0 0 --interactive"), "--frames", out);
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 1 0 0 --tf " + dir + "/missing.json"), "--tf", out);
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 1 0 0 --reference --frames 3"), "--reference", out);
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 1 0 0 --fov-deg 179"), "--fov-deg", out);
  requireRefused(test::runCli(in + " --eye 0 0 0 --dir 1 0 0 --method slicing --hq-region 0 0 8 8"), "ray cast", out);
  requireRefused(test::runCli("pick --in " + tube() + " --eye 0 0 0 --dir 0 1 0 --opacity-threshold 1.5"),
                 "--opacity-threshold");
  requireRefused(test::runCli("pick --in " + tube() + " --eye 0 0 0 --dir 0 1 0"), "--opacity-threshold");
  requireRefused(test::runCli("pick --in " + dir + " --eye 0 0 0 --dir 0 1 0 --opacity-threshold 0.5"), "--in");
}

TEST_CASE("cli: fly rides a centreline down the tube and writes its frames only when done", "[golden][cli][angioscopy]") {
  const std::string dir = test::makeTempDir("golden-fly");
  // Two segments along the tube's axis meeting at a node (the centrelines file of analyze).
  std::ofstream(dir + "/lines.json") << R"({"format": "angiofuse-centrelines", "version": 1,
    "nodes": [{"id": 0, "kind": "end", "point_mm": [-16, 0, 0]}, {"id": 1, "kind": "branch", "point_mm": [0, 0, 0]},
              {"id": 2, "kind": "end", "point_mm": [16, 0, 0]}],
    "segments": [{"id": 0, "from_node": 1, "to_node": 0, "points_mm": [[0, 0, 0], [-8, 0, 0], [-16, 0, 0]],
                  "radius_mm": [2.5, 2.5, 2.5]},
                 {"id": 1, "from_node": 1, "to_node": 2, "points_mm": [[0, 0, 0], [16, 0, 0]], "radius_mm": [2.5, 2.5]}]})";
  const std::string base = "fly --in " + tube() + " --centrelines " + dir + "/lines.json --width 24 --height 24 ";
  const auto r = test::runCli(base + "--segments 0 1 --speed-mm-per-s 40 --fps 10 --out " + dir + "/frames");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto j = r.json();
  CHECK(j["length_mm"].get<double>() == Approx(32.0));
  CHECK(j["frames"] == 9);  // 32 mm at 4 mm per frame, both ends included
  CHECK(fs::exists(dir + "/frames/frame_00000.png"));
  CHECK(fs::exists(dir + "/frames/frame_00008.png"));
  CHECK_FALSE(fs::exists(dir + "/frames/frame_00009.png"));
  // Down the lumen every frame sees the open far end dark and the wall lit around it.
  const Image mid = io::readImage(dir + "/frames/frame_00004.png").value();
  CHECK(grey(mid, 12, 12) < grey(mid, 1, 12));
  // Backwards from the far end.
  const auto back = test::runCli(base + "--segments 1 --speed-mm-per-s -16 --fps 4 --out " + dir + "/back");
  REQUIRE(back.exitCode == 0);
  CHECK(back.json()["frames"] == 5);
  // Refusals leave no frames.
  requireRefused(test::runCli(base + "--out " + dir + "/frames"), "not an empty folder");
  requireRefused(test::runCli(base + "--segments 7 --out " + dir + "/f2"), "segment 7", dir + "/f2");
  requireRefused(test::runCli(base + "--speed-mm-per-s 0 --out " + dir + "/f3"), "speed", dir + "/f3");
  requireRefused(test::runCli("fly --in " + tube() + " --centrelines " + dir + "/missing.json --out " + dir + "/f4"),
                 "missing.json", dir + "/f4");
  std::ofstream(dir + "/bad.json") << R"({"format": "angiofuse-centrelines", "version": 1, "nodes": [], "segments": [{}]})";
  requireRefused(test::runCli("fly --in " + tube() + " --centrelines " + dir + "/bad.json --out " + dir + "/f5"),
                 "bad.json", dir + "/f5");
  for (const auto& entry : fs::directory_iterator(dir)) CHECK(entry.path().filename().string().find("partial") == std::string::npos);
}

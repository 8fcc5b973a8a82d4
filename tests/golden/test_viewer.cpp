// The viewer under Xvfb: it opens a scene, shows each view, and its screenshot (read back from
// the swapchain image after the panels were drawn) holds, in the view's cell, the image the
// headless command renders of the same scene and camera, and the panels beside it.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "core/image.h"
#include "core/math.h"
#include "golden/cli_runner.h"
#include "io/image_io.h"
#include "support/test_paths.h"

namespace fs = std::filesystem;
using namespace af;

namespace {

constexpr int kViewPx = 96;

std::string underXvfb() {
  const std::string authFile = test::makeTempDir("xvfb-viewer") + "/Xauthority";
  std::ofstream{authFile};
  return "xvfb-run -a -f " + authFile + " -s '-screen 0 1024x768x24' " + test::viewerPath();
}

void requireOk(const test::CliResult& r) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.exitCode == 0);
}

// A scene of small phantoms: the vessel mesh, the CT slab under an unconfirmed registration (so
// the fused view carries its striped border), and the 3DRA volume as the volume view.
struct SceneFixture {
  std::string dir, scene, angio;
  SceneFixture() {
    dir = test::makeTempDir("viewer-scene");
    angio = dir + "/angio.nii.gz";
    requireOk(test::runCli("phantom --kind angio --size 64 --out " + angio));
    requireOk(test::runCli("phantom --kind ct --size 64 --out " + dir + "/ct.nii.gz"));
    requireOk(test::runCli("segment --in " + angio + " --out " + dir + "/vessels.ply"));
    std::ofstream(dir + "/T.json") << R"({"moving_from_fixed": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
        "verdict": "low confidence, for the test"})";
    scene = dir + "/scene.json";
    std::ofstream(scene) << R"({"carm": {"primary_deg": 20, "secondary_deg": 10, "sid_mm": 1200, "sod_mm": 800,
        "detector_px": [96, 96], "pixel_mm": 2.5},
      "mesh": {"file": "vessels.ply"},
      "soft_tissue": {"file": "ct.nii.gz", "transform_file": "T.json",
                      "slab": {"center_mm": [0, 0, 0], "normal": [0, 1, 0], "thickness_mm": 30}},
      "volume_view": {"file": "angio.nii.gz", "width": 96, "height": 96,
                      "camera": {"orbit": {"azimuth_deg": 30, "elevation_deg": 15}}, "render": {"tf": "3dra"}}})";
  }
};
const SceneFixture& fixture() {
  static const SceneFixture f;
  return f;
}

struct Shot {
  nlohmann::json summary;
  Image image;  // RGB of the whole window
};

Shot runView(const std::string& view, const std::string& extra = "") {
  const std::string png = fixture().dir + "/shot_" + view + ".png";
  const test::CliResult r =
      test::runProgram(underXvfb(), "--scene " + fixture().scene + " --view " + view + " --frames 3 --still --validation " +
                                        "--width " + std::to_string(kViewPx) + " --height " + std::to_string(kViewPx) +
                                        " --screenshot " + png + " " + extra);
  requireOk(r);
  Shot s;
  s.summary = r.json();
  REQUIRE(s.summary.is_object());
  CHECK(s.summary["frames"] == 3);
  CHECK(s.summary["validation"] == true);
  auto image = io::readImage(png);
  REQUIRE(image.ok());
  s.image = std::move(image).value();
  REQUIRE(s.image.width == s.summary["window"][0].get<int>());
  REQUIRE(s.image.height == s.summary["window"][1].get<int>());
  return s;
}

// The screenshot's pixels in a rectangle, as an RGB image.
Image crop(const Image& im, int x0, int y0, int w, int h) {
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = im.at(x0 + x, y0 + y, std::min(c, im.channels - 1));
  return out;
}
Image cellOf(const Shot& s, const std::string& view) {
  for (const auto& c : s.summary["cells"])
    if (c["view"] == view) return crop(s.image, c["x"], c["y"], c["width"], c["height"]);
  FAIL("no cell for " << view);
  return {};
}

// The fraction of pixels whose channels all lie within `tolerance` (in 8-bit steps) of b's.
double fractionWithin(const Image& a, const Image& b, int tolerance) {
  REQUIRE(a.width == b.width);
  REQUIRE(a.height == b.height);
  int64_t close = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      bool ok = true;
      for (int c = 0; c < 3; ++c)
        ok &= std::abs(a.at(x, y, c) - b.at(x, y, std::min(c, b.channels - 1))) * 255.0 <= tolerance + 0.5;
      close += ok;
    }
  return double(close) / (double(a.width) * a.height);
}

double meanOf(const Image& im) {
  double sum = 0.0;
  for (float v : im.pixels) sum += v;
  return sum / double(im.pixels.size());
}

// The panel column: Dear ImGui's window with text in it (many grey levels, bright text pixels).
void requirePanels(const Shot& s) {
  const Image panel = crop(s.image, kViewPx, 0, s.image.width - kViewPx, 300);
  std::set<int> levels;
  int64_t bright = 0;
  for (int y = 0; y < panel.height; ++y)
    for (int x = 0; x < panel.width; ++x) {
      levels.insert(int(panel.at(x, y, 0) * 255.0f) / 8 * 1024 + int(panel.at(x, y, 1) * 255.0f) / 8 * 32 +
                    int(panel.at(x, y, 2) * 255.0f) / 8);
      bright += panel.at(x, y, 0) > 0.8f && panel.at(x, y, 1) > 0.8f && panel.at(x, y, 2) > 0.8f;
    }
  CHECK(levels.size() > 20);
  CHECK(bright > 200);  // text
}

// The view's cell against the image the headless command writes (`args` after the output
// option): nearly every pixel within `tolerance` 8-bit steps, and not a blank cell.
double cellAgainstHeadless(const Shot& s, const std::string& view, const std::string& command, const std::string& args,
                           int tolerance) {
  const std::string headless = fixture().dir + "/" + view + "_headless.png";
  requireOk(test::runCli(command + " --out " + headless + args));
  const Image cell = cellOf(s, view), expected = io::readImage(headless).value();
  CHECK(meanOf(cell) > 0.01);
  requirePanels(s);
  return fractionWithin(cell, expected, tolerance);
}

std::string numbers(const nlohmann::json& values) {
  std::string out;
  for (const auto& v : values) out.append(" ").append(v.dump());
  return out;
}

}  // namespace

TEST_CASE("viewer: the fused view's cell is the headless render of the scene, its striped border included",
          "[golden][viewer][screenshots]") {
  const Shot s = runView("fused");
  CHECK(s.summary["fused"]["registration_unconfirmed"] == true);
  CHECK(s.summary["views"]["fused"]["still"]["frames"] == 1);
  CHECK(cellAgainstHeadless(s, "fused", "render --scene " + fixture().scene, "", 2) > 0.995);
}

TEST_CASE("viewer: the volume view's cell is the headless render of the scene's volume view", "[golden][viewer][screenshots]") {
  const Shot s = runView("volume");
  CHECK(cellAgainstHeadless(s, "volume", "render --scene " + fixture().scene + " --view volume", "", 1) > 0.999);
}

TEST_CASE("viewer: the MPR view's cell is the mpr command's plane, under the cursor's marks", "[golden][viewer][screenshots]") {
  const Shot s = runView("mpr");
  const nlohmann::json m = s.summary["mpr"];
  CHECK(m["plane"] == "axial");
  const std::string args = " --plane axial --cursor" + numbers(m["cursor_mm"]) + " --pixel-mm " + m["pixel_mm"].dump() +
                           " --width " + m["width"].dump() + " --height " + m["height"].dump() + " --window" +
                           numbers(m["window"]);
  // The cursor's ticks and ring cover about 80 of the 9216 pixels.
  const double within = cellAgainstHeadless(s, "mpr", "mpr --in " + fixture().angio, args, 1);
  CHECK(within > 0.98);
  CHECK(within < 1.0);  // the cursor is drawn
}

TEST_CASE("viewer: the angioscopy view's cell is the endoscope command's view from the same eye",
          "[golden][viewer][screenshots]") {
  const Shot s = runView("angioscopy");
  const nlohmann::json a = s.summary["angioscopy"];
  const std::string args = " --eye" + numbers(a["eye_mm"]) + " --dir" + numbers(a["dir"]) + " --up" + numbers(a["up"]) +
                           " --fov-deg " + a["fov_deg"].dump() + " --near-mm " + a["near_mm"].dump() + " --width " +
                           a["width"].dump() + " --height " + a["height"].dump();
  CHECK(cellAgainstHeadless(s, "angioscopy", "endoscope --in " + fixture().angio, args, 1) > 0.999);
}

TEST_CASE("viewer: the grid shows the four views side by side, each its own image", "[golden][viewer][screenshots]") {
  const Shot s = runView("grid");
  REQUIRE(s.summary["cells"].size() == 4);
  std::vector<Image> cells;
  for (const char* v : {"fused", "volume", "mpr", "angioscopy"}) {
    CHECK(s.summary["views"][v]["frames"].get<int>() >= 1);
    cells.push_back(cellOf(s, v));
    CHECK(meanOf(cells.back()) > 0.01);
  }
  for (size_t i = 0; i < cells.size(); ++i)
    for (size_t j = i + 1; j < cells.size(); ++j) CHECK(fractionWithin(cells[i], cells[j], 8) < 0.9);
  requirePanels(s);
}

TEST_CASE("viewer: scripted angioscopy frames move and fly the camera, and a dragged ruler's ends lie where pick finds the wall",
          "[golden][viewer][screenshots]") {
  const test::CliResult r = test::runProgram(underXvfb(), "--scene " + fixture().scene +
                                                              " --view angioscopy --frames 40 --width 96 --height 96 --validation");
  requireOk(r);
  const nlohmann::json j = r.json();
  CHECK(j["views"]["angioscopy"]["moving"]["frames"].get<int>() > 0);
  CHECK(j["angioscopy"]["flown_mm"].get<double>() > 0.5);  // along the nearest centreline from mid-run
  REQUIRE(j["angioscopy"]["rulers"].size() == 1);
  const nlohmann::json ruler = j["angioscopy"]["rulers"][0];
  // Each end (the second one dragged after the ruler was made) is the pick along its ray.
  std::vector<Vec3> picked;
  for (const auto& end : ruler["ends"]) {
    const test::CliResult p = test::runCli("pick --in " + fixture().angio + " --opacity-threshold 0.5 --eye" +
                                           numbers(end["ray_origin_mm"]) + " --dir" + numbers(end["ray_dir"]));
    requireOk(p);
    const nlohmann::json pj = p.json();
    REQUIRE(pj["hit"] == true);
    const Vec3 a(pj["point_mm"][0].get<double>(), pj["point_mm"][1].get<double>(), pj["point_mm"][2].get<double>());
    const Vec3 b(end["point_mm"][0].get<double>(), end["point_mm"][1].get<double>(), end["point_mm"][2].get<double>());
    INFO("pick " << pj.dump() << "\nruler end " << end.dump());
    CHECK(glm::length(a - b) < 0.5);  // the sample lattices start 0.1 mm apart (the camera's near plane)
    picked.push_back(a);
  }
  CHECK(std::abs(ruler["length_mm"].get<double>() - glm::length(picked[1] - picked[0])) < 1.0);
  CHECK(ruler["length_mm"].get<double>() > 0.5);
}

TEST_CASE("viewer: a scene that cannot be opened is refused with its name, before any window", "[golden][viewer]") {
  const std::string dir = test::makeTempDir("viewer-bad-scene");
  std::ofstream(dir + "/bad.json") << R"({"carm": {"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200, "sod_mm": 800,
      "detector_px": [64, 64], "pixel_mm": 1}, "mesh": {"file": "nothere.ply"}})";
  for (const std::string& scene : {dir + "/missing.json", dir + "/bad.json"}) {
    const test::CliResult r = test::runProgram("env -u DISPLAY -u WAYLAND_DISPLAY " + test::viewerPath(),
                                               "--scene " + scene + " --frames 2");
    INFO(r.err);
    CHECK(r.exitCode == 1);
    CHECK(r.err.find("angiofuse-viewer: error:") != std::string::npos);
    CHECK(r.err.find(scene == dir + "/bad.json" ? "nothere.ply" : "missing.json") != std::string::npos);
    CHECK(r.err.find("no display") == std::string::npos);  // the scene was refused first
  }
}

TEST_CASE("viewer: the fused view checks for patient motion on its schedule and reports the verdict", "[golden][viewer]") {
  // The phantom session: its frames were taken at its pose and the patient did not move.
  // Steps run only in the frame period's spare time: 90 frames leave room for a whole check even
  // when the 2-core VM is loaded (40 were once too few under load 6).
  const test::CliResult still = test::runProgram(underXvfb(), "--view fused --frames 90 --still --width 128 --height 128 "
                                                              "--motion-check-period 1 --validation");
  requireOk(still);
  const nlohmann::json j = still.json();
  INFO(j["motion_check"].dump());
  CHECK(j["motion_check"]["finished"].get<int>() >= 1);
  CHECK(j["motion_check"]["verdict"] == "still");
  CHECK(j["motion_check"]["displacement_mm"].get<double>() < 0.5);
  // The test scene has no fluoroscopy layer (black frames): nothing to compare, so it cannot
  // tell, and says so (moved: the overlay is not confirmed).
  const test::CliResult dark = test::runProgram(underXvfb(), "--scene " + fixture().scene + " --view fused --frames 60 --still "
                                                             "--motion-check-period 1");
  requireOk(dark);
  const nlohmann::json d = dark.json();
  INFO(d["motion_check"].dump());
  CHECK(d["motion_check"]["finished"].get<int>() >= 1);
  CHECK(d["motion_check"]["verdict"].get<std::string>().rfind("inconclusive", 0) == 0);
  CHECK(d["motion_check"]["moved"] == true);
  // Off when asked.
  const test::CliResult off = test::runProgram(underXvfb(), "--view fused --frames 2 --still --width 128 --height 128 "
                                                            "--motion-check-period 0");
  requireOk(off);
  CHECK_FALSE(off.json().contains("motion_check"));
}

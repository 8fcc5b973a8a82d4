// Issue 15, part 2, on the command line: `fluoro --patient-motion` simulates a patient who
// moved, `motion-check` tells still from moved frames, estimates the correction (T.json out,
// exit 3 when it is not confirmed), and refuses frames and poses that do not go together.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "golden/cli_checks.h"
#include "io/image_io.h"
#include "io/transform_json.h"
#include "support/test_paths.h"

using namespace af;
using test::requireExit;
using test::requireFailure;
namespace fs = std::filesystem;

namespace {

// The C-arm poses, the CT phantom and frames of it, still and after a rigid motion: 2 degrees
// about the head's long axis and 1.5 mm to the right.
struct MotionFiles {
  std::string dir;
  MotionFiles() : dir(test::makeTempDir("golden-motion")) {
    const double a = 2.0 * M_PI / 180.0;
    std::ofstream(dir + "/motion.json") << "{\"moving_from_fixed\": [[" << std::cos(a) << ", " << -std::sin(a)
                                        << ", 0, 1.5], [" << std::sin(a) << ", " << std::cos(a)
                                        << ", 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}";
    for (const auto& [name, primary] : {std::pair{"ap", 0}, {"lat", 90}})
      requireExit(test::runCli("carm --primary " + std::to_string(primary) + " --secondary 0 --sid 1200 --sod 800 "
                               "--detector-px 256 256 --pixel-mm 1.2 --save-pose " + dir + "/" + name + ".json"), 0);
    requireExit(test::runCli("phantom --kind ct --size 128 --out " + dir + "/ct.nii.gz"), 0);
    requireExit(test::runCli("fluoro --carm " + dir + "/ap.json --frames 1 --out " + dir + "/still"), 0);
    for (const char* view : {"ap", "lat"})
      requireExit(test::runCli("fluoro --carm " + dir + "/" + view + ".json --frames 1 --patient-motion " + dir +
                               "/motion.json --out " + dir + "/moved_" + view), 0);
  }
  std::string check(const std::string& view, const std::string& frame) const {
    return "motion-check --volume " + dir + "/ct.nii.gz --carm " + dir + "/" + view + ".json --frame " + dir + "/" + frame +
           "/frame_00000.png";
  }
};

const MotionFiles& files() {
  static const MotionFiles f;
  return f;
}

}  // namespace

TEST_CASE("cli: motion-check passes a still frame and flags a moved one", "[golden][cli][motion]") {
  const MotionFiles& f = files();
  auto still = test::runCli(f.check("ap", "still"));
  requireExit(still, 0);
  CHECK(still.json()["moved"] == false);
  CHECK(still.json()["verdict"] == "still");
  CHECK(still.json()["similarity"].get<double>() > 0.95);
  CHECK(still.json()["displacement_mm"].get<double>() < 0.3);
  CHECK(still.json()["views"].size() == 1);

  auto moved = test::runCli(f.check("ap", "moved_ap"));
  requireExit(moved, 0);
  CHECK(moved.json()["moved"] == true);
  CHECK(moved.json()["verdict"] == "moved");
  CHECK(moved.json()["displacement_mm"].get<double>() > 1.0);
  CHECK(moved.json()["similarity"].get<double>() < still.json()["similarity"].get<double>());
}

TEST_CASE("cli: motion-check --estimate on two views writes the correction as T.json", "[golden][cli][motion]") {
  const MotionFiles& f = files();
  const std::string out = f.dir + "/correction.json";
  auto r = test::runCli(f.check("ap", "moved_ap") + " --second-carm " + f.dir + "/lat.json --second-frame " + f.dir +
                        "/moved_lat/frame_00000.png --estimate --out " + out);
  requireExit(r, 0);
  const auto j = r.json();
  CHECK(j["moved"] == true);
  CHECK(j["views"].size() == 2);
  CHECK(j["estimate_verdict"] == "confirmed");
  CHECK(j["confidence"].get<double>() > 0.5);
  // The correction is the inverse of the motion: a point the motion took to M X comes back.
  const Mat4 truth = io::readTransformFile(f.dir + "/motion.json").value();
  const Mat4 correction = io::readTransformFile(out).value();
  double worst = 0.0;
  for (const Vec3 p : {Vec3(60, 0, 0), Vec3(0, 60, 0), Vec3(0, 0, 60), Vec3(-40, 40, -40), Vec3(0.0)})
    worst = std::max(worst, glm::length(transformPoint(correction * truth, p) - p));
  INFO("largest residual " << worst << " mm");
  CHECK(worst < 1.0);
  CHECK(io::transformFileVerdict(out) == "confirmed");
}

TEST_CASE("cli: motion-check refuses what does not go together, and says when it cannot tell", "[golden][cli][motion]") {
  const MotionFiles& f = files();
  requireFailure(test::runCli(f.check("ap", "still") + " --second-carm " + f.dir + "/lat.json"), "go together");
  requireFailure(test::runCli(f.check("ap", "still") + " --out " + f.dir + "/never.json"), "needs --estimate");
  CHECK_FALSE(fs::exists(f.dir + "/never.json"));
  // A frame of another detector size than its pose.
  requireExit(test::runCli("carm --primary 0 --secondary 0 --sid 1200 --sod 800 --detector-px 200 256 --pixel-mm 1.2 "
                           "--save-pose " + f.dir + "/narrow.json"), 0);
  requireFailure(test::runCli(f.check("narrow", "still")), "200 x 256");
  // A colour image.
  Image colour(256, 256, 3);
  REQUIRE(io::writePng(colour, f.dir + "/colour.png", {0.0, 1.0}).ok());
  requireFailure(test::runCli("motion-check --volume " + f.dir + "/ct.nii.gz --carm " + f.dir + "/ap.json --frame " + f.dir +
                              "/colour.png"), "grey");
  std::ofstream(f.dir + "/scaled.json") << R"({"moving_from_fixed": [[1.1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})";
  requireFailure(test::runCli(f.check("ap", "still") + " --registration " + f.dir + "/scaled.json"), "rigid");
  requireFailure(test::runCli(f.check("ap", "still") + " --threshold-mm 0"), "threshold");
  requireFailure(test::runCli(f.check("ap", "still") + " --attenuation foo"), "hu or mu");
  requireFailure(test::runCli("motion-check --volume " + f.dir + "/missing.nii.gz --carm " + f.dir + "/ap.json --frame " +
                              f.dir + "/still/frame_00000.png"), "missing.nii.gz");
  // The lateral frame given with the frontal pose: the check cannot tell, says so, exits 3.
  auto wrong = test::runCli(f.check("ap", "moved_lat"));
  requireExit(wrong, 3);
  CHECK(wrong.json()["moved"] == true);
  CHECK(wrong.json()["verdict"].get<std::string>().rfind("inconclusive", 0) == 0);
  CHECK(wrong.err.find("inconclusive") != std::string::npos);
}

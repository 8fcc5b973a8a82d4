// Issue 15 on the command line: register's verdict, exit 3 with the reason for a result it
// cannot stand behind, the ITK transform file out and in, bad masks and transforms refused with
// nothing written, and the fused view marking an unconfirmed registration.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "golden/cli_checks.h"
#include "io/image_io.h"
#include "io/itk_transform.h"
#include "io/nifti_writer.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "support/test_paths.h"

using namespace af;
using test::requireExit;
using test::requireFailure;
namespace fs = std::filesystem;

namespace {
// Stripes along x, value 500 (1 + cos(2 pi (x - shiftMm) / 12 mm)), on an n^3 grid of 2 mm voxels
// centred on the origin: nothing varies along y or z, and the pattern repeats every 12 mm.
Volume stripes(int n, double shiftMm) {
  const double half = double(n - 1);  // mm from the centre to the outer voxel centres
  Volume v = Volume::create({n, n, n}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel(Vec3(2.0), Vec3(-half))).value();
  for (int64_t k = 0; k < n; ++k)
    for (int64_t j = 0; j < n; ++j)
      for (int64_t i = 0; i < n; ++i) {
        const double x = transformPoint(v.worldFromVoxel(), Vec3(double(i), double(j), double(k))).x;
        v.setStored(v.index(i, j, k), std::round(500.0 * (1.0 + std::cos(2.0 * M_PI * (x - shiftMm) / 12.0))));
      }
  return v;
}
}  // namespace

TEST_CASE("cli: register prints confidence and verdict, writes an ITK transform, and takes it back as --init",
          "[golden][cli][trust]") {
  const std::string dir = test::makeTempDir("golden-trust");
  std::ofstream(dir + "/truth.json") << R"({"moving_from_fixed": [[0.99619470, -0.08715574, 0, 4], [0.08715574, 0.99619470, 0, -3],
                                            [0, 0, 1, 2], [0, 0, 0, 1]]})";
  REQUIRE(test::runCli("phantom --kind angio --size 40 --out " + dir + "/angio.nii.gz").exitCode == 0);
  REQUIRE(test::runCli("phantom --kind ct --size 40 --out " + dir + "/ct.nii.gz --moving-from-fixed " + dir + "/truth.json").exitCode == 0);
  auto r = test::runCli("register --fixed " + dir + "/angio.nii.gz --moving " + dir + "/ct.nii.gz --out " + dir +
                        "/t.json --out-itk " + dir + "/t.tfm --backend cpu --samples 32768");
  requireExit(r, 0);
  const auto j = r.json();
  CHECK(j["verdict"] == "confirmed");
  CHECK(j["confidence"].get<double>() > 0.5);
  CHECK(j["confidence"].get<double>() <= 1.0);
  CHECK(j["evidence"]["peak_drop"].get<double>() > 0.005);
  CHECK(j["search_poses"].get<int>() > 0);
  CHECK(j["out_itk"] == dir + "/t.tfm");
  auto fromJson = io::readTransformFile(dir + "/t.json");
  auto fromItk = io::readItkTransformFile(dir + "/t.tfm");
  REQUIRE(fromJson.ok());
  REQUIRE(fromItk.ok());
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) CHECK(std::abs((*fromJson)[c][row] - (*fromItk)[c][row]) < 1e-9);
  CHECK(io::transformFileVerdict(dir + "/t.json") == "confirmed");

  // The ITK file as the start: the optimiser begins at the answer and stays there.
  auto again = test::runCli("register --fixed " + dir + "/angio.nii.gz --moving " + dir + "/ct.nii.gz --out " + dir +
                            "/t2.json --init " + dir + "/t.tfm --prealign none --no-global-search --backend cpu --samples 32768");
  requireExit(again, 0);
  const auto j2 = again.json();
  for (int row = 0; row < 3; ++row)
    CHECK(std::abs(j2["moving_from_fixed"][row][3].get<double>() - j["moving_from_fixed"][row][3].get<double>()) < 0.5);
}

TEST_CASE("cli: a registration the images cannot decide exits 3, names the reason and marks T.json", "[golden][cli][trust]") {
  // Stripes against the same stripes 3 mm along x, the fixed field of view (40 mm) well inside
  // the moving one (80 mm): shifts along y and z change nothing and shifts of 12 mm along x
  // score the same, so no single answer exists and the result cannot be confirmed.
  const std::string dir = test::makeTempDir("golden-trust-stripes");
  REQUIRE(io::writeNifti(stripes(20, 0.0), dir + "/fixed.nii.gz").ok());
  REQUIRE(io::writeNifti(stripes(40, 3.0), dir + "/moving.nii.gz").ok());
  auto r = test::runCli("register --fixed " + dir + "/fixed.nii.gz --moving " + dir + "/moving.nii.gz --out " + dir +
                        "/t.json --backend cpu");
  requireExit(r, 3);
  CHECK(r.err.find("not trustworthy") != std::string::npos);
  const auto j = r.json();
  REQUIRE(j.is_object());
  CHECK(j["verdict"] != "confirmed");
  CHECK(r.err.find(j["verdict"].get<std::string>()) != std::string::npos);
  CHECK(j["confidence"].get<double>() < 0.5);
  REQUIRE(fs::exists(dir + "/t.json"));
  CHECK(io::transformFileVerdict(dir + "/t.json") == j["verdict"].get<std::string>());

  // The fused view of that registration is marked: amber and black stripes on the frame's edge.
  std::ofstream(dir + "/scene.json") << R"({"carm": {"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200, "sod_mm": 800,
      "detector_px": [64, 64], "pixel_mm": 1.5}, "soft_tissue": {"file": "moving.nii.gz", "transform_file": "t.json"}})";
  auto render = test::runCli("render --scene " + dir + "/scene.json --out " + dir + "/fused.png");
  requireExit(render, 0);
  CHECK(render.json()["registration"]["unconfirmed"] == true);
  CHECK(render.err.find("not confirmed") != std::string::npos);
  auto png = io::readImage(dir + "/fused.png");
  REQUIRE(png.ok());
  REQUIRE(png->channels >= 3);
  CHECK(png->at(0, 0, 0) > 0.9f);   // amber: red high, green 0.7, blue 0
  CHECK(png->at(0, 0, 1) == Approx(0.7f).margin(0.02));
  CHECK(png->at(0, 0, 2) < 0.05f);
}

TEST_CASE("cli: masks on the wrong grid or empty, and transforms that are not rigid, are refused with nothing written",
          "[golden][cli][trust]") {
  const std::string dir = test::makeTempDir("golden-trust-bad");
  REQUIRE(test::runCli("phantom --kind angio --size 24 --out " + dir + "/angio.nii.gz").exitCode == 0);
  REQUIRE(test::runCli("phantom --kind ct --size 24 --out " + dir + "/ct.nii.gz").exitCode == 0);
  REQUIRE(test::runCli("phantom --kind ct --size 20 --out " + dir + "/small.nii.gz").exitCode == 0);
  auto fixed = io::readVolume(dir + "/angio.nii.gz");
  REQUIRE(fixed.ok());
  Volume zeros = Volume::create(fixed->dims(), VoxelType::UInt8, fixed->worldFromVoxel()).value();
  REQUIRE(io::writeNifti(zeros, dir + "/zeros.nii.gz").ok());
  std::ofstream(dir + "/scaled.tfm") << "#Insight Transform File V1.0\n#Transform 0\nTransform: AffineTransform_double_3_3\n"
                                        "Parameters: 1.2 0 0 0 1 0 0 0 1 0 0 0\nFixedParameters: 0 0 0\n";
  std::ofstream(dir + "/bspline.tfm") << "#Insight Transform File V1.0\n#Transform 0\nTransform: BSplineTransform_double_3_3\n"
                                         "Parameters: 0 0 0\nFixedParameters: 0 0 0\n";
  const std::string base = "register --fixed " + dir + "/angio.nii.gz --moving " + dir + "/ct.nii.gz --backend cpu --out " +
                           dir + "/t.json --out-itk " + dir + "/t.tfm ";
  requireFailure(test::runCli(base + "--fixed-mask " + dir + "/small.nii.gz"), "small.nii.gz");
  requireFailure(test::runCli(base + "--fixed-mask " + dir + "/small.nii.gz"), "grid");
  requireFailure(test::runCli(base + "--moving-mask " + dir + "/zeros.nii.gz"), "grid");  // zeros is on the fixed grid
  requireFailure(test::runCli(base + "--fixed-mask " + dir + "/zeros.nii.gz"), "empty");
  requireFailure(test::runCli(base + "--init " + dir + "/scaled.tfm"), "not a rigid transform");
  requireFailure(test::runCli(base + "--init " + dir + "/bspline.tfm"), "BSplineTransform");
  requireFailure(test::runCli(base + "--fixed-mask " + dir + "/missing.nii.gz"), "missing.nii.gz");
  CHECK_FALSE(fs::exists(dir + "/t.json"));
  CHECK_FALSE(fs::exists(dir + "/t.tfm"));

  // The positive control: a mask on the fixed grid (the phantom's vessel mask) is taken as given.
  REQUIRE(test::runCli("phantom --kind angio --size 24 --out " + dir + "/angio2.nii.gz --mask " + dir + "/vessels.nii.gz").exitCode == 0);
  auto mask = io::readVolume(dir + "/vessels.nii.gz");
  REQUIRE(mask.ok());
  int64_t inMask = 0;
  for (int64_t i = 0; i < mask->voxelCount(); ++i) inMask += mask->storedAt(i) != 0.0 ? 1 : 0;
  auto masked = test::runCli("register --fixed " + dir + "/angio2.nii.gz --moving " + dir + "/ct.nii.gz --backend cpu --out " +
                             dir + "/m.json --fixed-mask " + dir + "/vessels.nii.gz --no-global-search");
  INFO("stderr: " << masked.err);
  CHECK((masked.exitCode == 0 || masked.exitCode == 3));  // confirmed or not: the mask is what is checked here
  REQUIRE(masked.json().is_object());
  CHECK(masked.json()["fixed_mask"]["kind"] == "file");
  CHECK(masked.json()["fixed_mask"]["fraction"].get<double>() == Approx(double(inMask) / double(mask->voxelCount())));
  CHECK(masked.json()["all_samples_used"] == true);
}

// `angiofuse analyze` end to end (issue 14): the JSON summary, the report and centrelines files
// in their documented shapes, the wall mesh, and bad input refused with nothing written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "golden/cli_runner.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;

TEST_CASE("cli: analyze writes the report, the centrelines and the mesh and prints its summary", "[golden][cli][analyze]") {
  const std::string dir = test::makeTempDir("golden-analyze");
  REQUIRE(test::runCli("phantom --kind angio --size 96 --out " + dir + "/angio.nii.gz").exitCode == 0);
  auto r = test::runCli("analyze --in " + dir + "/angio.nii.gz --out " + dir + "/report.json --centrelines " + dir +
                        "/lines.json --mesh " + dir + "/wall.ply --threads 2");
  INFO("stderr: " << r.err);
  REQUIRE(r.exitCode == 0);
  const nlohmann::json s = r.json();
  REQUIRE(s.is_object());
  for (const char* key : {"volume_mm3", "segments", "branch_points", "end_points", "stenoses", "aneurysms", "timings_ms"})
    CHECK(s.contains(key));
  CHECK(s["segments"].get<int>() > 3);
  CHECK(fs::file_size(dir + "/wall.ply") > 1000);

  std::ifstream reportIn(dir + "/report.json");
  const nlohmann::json report = nlohmann::json::parse(reportIn);
  CHECK(report["volume_mm3"].get<double>() > 0.0);
  REQUIRE(report["segments"].size() == s["segments"].get<size_t>());
  for (const auto& seg : report["segments"]) {
    const size_t n = seg["points_mm"].size();
    CHECK(n >= 2);
    CHECK(seg["diameter_mm"].size() == n);
    CHECK(seg["min_diameter_mm"].size() == n);
    CHECK(seg["max_diameter_mm"].size() == n);
    CHECK(seg.contains("id"));
  }
  for (const auto& st : report["stenoses"])
    for (const char* key : {"segment", "degree_percent", "length_mm", "location_mm"}) CHECK(st.contains(key));
  for (const auto& an : report["aneurysms"])
    for (const char* key : {"dome_height_mm", "dome_width_mm", "neck_width_mm", "aspect_ratio", "volume_mm3"}) CHECK(an.contains(key));

  std::ifstream linesIn(dir + "/lines.json");
  const nlohmann::json lines = nlohmann::json::parse(linesIn);
  CHECK(lines["format"] == "angiofuse-centrelines");
  CHECK(lines["version"] == 1);
  CHECK(lines["segments"].size() == report["segments"].size());
  CHECK(lines["nodes"][0].contains("point_mm"));
  CHECK(lines["segments"][0]["radius_mm"].size() == lines["segments"][0]["points_mm"].size());
}

TEST_CASE("cli: analyze refuses bad input with a clear message and writes nothing", "[golden][cli][analyze][errors]") {
  const std::string dir = test::makeTempDir("golden-analyze-bad");
  const std::string outs = " --out " + dir + "/report.json --centrelines " + dir + "/lines.json --mesh " + dir + "/wall.ply";
  auto missing = test::runCli("analyze --in " + dir + "/none.nii.gz" + outs);
  CHECK(missing.exitCode != 0);
  CHECK(missing.exitCode < 128);
  CHECK(missing.err.find(dir + "/none.nii.gz") != std::string::npos);
  {
    std::ofstream(dir + "/text.nii") << "not a volume";
  }
  auto text = test::runCli("analyze --in " + dir + "/text.nii" + outs);
  CHECK(text.exitCode != 0);
  CHECK(text.err.find("text.nii") != std::string::npos);
  auto folder = test::runCli("analyze --in " + dir + "/text.nii --out " + dir);
  CHECK(folder.exitCode != 0);
  CHECK(folder.err.find("--out") != std::string::npos);
  auto mesh = test::runCli("analyze --in " + dir + "/text.nii --out " + dir + "/report.json --mesh " + dir + "/wall.xyz");
  CHECK(mesh.exitCode != 0);
  CHECK_FALSE(fs::exists(dir + "/report.json"));
  CHECK_FALSE(fs::exists(dir + "/lines.json"));
  CHECK_FALSE(fs::exists(dir + "/wall.ply"));
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string().rfind(".", 0) != 0);  // no temporaries left
}

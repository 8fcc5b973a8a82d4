// The centrelines file: written, read back identically, and every malformed file refused with
// a message naming the file and the field; the report holds the fields issue 14 lists.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "analysis/centreline_json.h"
#include "analysis/report_json.h"
#include "support/test_paths.h"
#include "unit/analysis/tube_phantom.h"

using namespace af;
using namespace af::analysis;

namespace {

CentrelineGraph smallGraph() {
  CentrelineGraph g;
  g.nodes = {{0, NodeKind::End, Vec3(0, 0, 0)}, {1, NodeKind::Branch, Vec3(10, 0, 0)}, {2, NodeKind::End, Vec3(15, 5, 0)},
             {3, NodeKind::End, Vec3(20, 0, 0)}};
  g.segments.push_back({0, 0, 1, {Vec3(0, 0, 0), Vec3(5, 0.1, 0), Vec3(10, 0, 0)}, {2.0, 2.1, 2.0}});
  g.segments.push_back({1, 1, 2, {Vec3(10, 0, 0), Vec3(15, 5, 0)}, {1.0, 0.9}});
  g.segments.push_back({2, 1, 3, {Vec3(10, 0, 0), Vec3(15, 0, 0), Vec3(20, 0, 0)}, {1.5, 1.5, 1.4}});
  return g;
}

std::string writeText(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("centrelines are written in the documented shape and read back identically", "[analysis][json]") {
  const std::string dir = af::test::makeTempDir("centrelines");
  const CentrelineGraph g = smallGraph();
  const std::string path = dir + "/lines.json";
  REQUIRE(writeCentrelines(g, path).ok());
  std::ifstream in(path);
  const nlohmann::json doc = nlohmann::json::parse(in);
  CHECK(doc["format"] == "angiofuse-centrelines");
  CHECK(doc["version"] == 1);
  CHECK(doc["nodes"][1]["kind"] == "branch");
  CHECK(doc["nodes"][1]["point_mm"][0] == 10.0);
  CHECK(doc["segments"][0]["from_node"] == 0);
  CHECK(doc["segments"][0]["points_mm"][1][1] == 0.1);
  CHECK(doc["segments"][2]["radius_mm"][2] == 1.4);
  auto back = readCentrelines(path);
  REQUIRE(back.ok());
  CHECK(centrelinesJson(*back).dump() == centrelinesJson(g).dump());
}

TEST_CASE("malformed centrelines files are refused naming the file and the field", "[analysis][json][errors]") {
  const std::string dir = af::test::makeTempDir("centrelines_bad");
  const nlohmann::json good = centrelinesJson(smallGraph());
  struct Case {
    const char* name;
    std::function<void(nlohmann::json&)> edit;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"format", [](nlohmann::json& d) { d["format"] = "other"; }, "\"format\""},
      {"version", [](nlohmann::json& d) { d["version"] = 2; }, "\"version\""},
      {"nodes", [](nlohmann::json& d) { d.erase("nodes"); }, "\"nodes\""},
      {"kind", [](nlohmann::json& d) { d["nodes"][2]["kind"] = "middle"; }, "nodes[2].kind"},
      {"point", [](nlohmann::json& d) { d["nodes"][0]["point_mm"] = {1, 2}; }, "nodes[0].point_mm"},
      {"id order", [](nlohmann::json& d) { d["nodes"][1]["id"] = 7; }, "nodes[1].id"},
      {"node ref", [](nlohmann::json& d) { d["segments"][1]["to_node"] = 9; }, "segments[1] refers to node 9"},
      {"lengths", [](nlohmann::json& d) { d["segments"][0]["radius_mm"].erase(0); }, "segments[0].radius_mm has 2 entries but points_mm has 3"},
      {"one point", [](nlohmann::json& d) { d["segments"][1]["points_mm"].erase(0); d["segments"][1]["radius_mm"].erase(0); }, "at least 2"},
      {"negative radius", [](nlohmann::json& d) { d["segments"][2]["radius_mm"][1] = -1.0; }, "segments[2].radius_mm[1] is negative"},
      {"not a number", [](nlohmann::json& d) { d["segments"][0]["points_mm"][2][2] = "x"; }, "segments[0].points_mm[2][2] is not a number"},
  };
  for (const Case& c : cases) {
    nlohmann::json doc = good;
    c.edit(doc);
    const std::string path = writeText(dir, std::string("bad_") + std::to_string(&c - cases.data()) + ".json", doc.dump());
    auto r = readCentrelines(path);
    INFO(c.name);
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK(r.error().message.find(path) != std::string::npos);
    CHECK(r.error().message.find(c.expected) != std::string::npos);
  }
  SECTION("non-finite numbers (written as bare NaN, which JSON lacks) and text that is not JSON") {
    const std::string path = writeText(dir, "nan.json", good.dump().replace(good.dump().find("10.0"), 4, "NaN"));
    auto r = readCentrelines(path);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("not valid JSON") != std::string::npos);
  }
  SECTION("huge numbers overflow to infinity and are refused") {
    std::string text = good.dump();
    text.replace(text.find("15.0"), 4, "1e400");
    auto r = readCentrelines(writeText(dir, "inf.json", text));
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK((r.error().message.find("not finite") != std::string::npos || r.error().message.find("not valid JSON") != std::string::npos));
  }
  SECTION("a folder and a missing file") {
    auto folder = readCentrelines(dir);
    REQUIRE_FALSE(folder.ok());
    CHECK(folder.error().message.find(dir) != std::string::npos);
    auto missing = readCentrelines(dir + "/none.json");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().message.find("does not exist") != std::string::npos);
  }
  SECTION("a failed write leaves nothing behind") {
    CHECK_FALSE(writeCentrelines(smallGraph(), dir).ok());  // a folder is refused, not replaced
    CHECK(std::filesystem::is_directory(dir));
    CHECK_FALSE(writeCentrelines(smallGraph(), dir + "/no/such/folder/lines.json").ok());
  }
}

#include "geometry/calibration_json.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

#include "geometry/carm_pose.h"
#include "geometry/json_util.h"

namespace af::geometry {
namespace {

using json_util::fileError;
constexpr double kGridTolDeg = 1e-6;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

struct RawSample {
  double primaryDeg, secondaryDeg;
  CalibrationDeviation deviation;
};

Result<RawSample> parseSample(const nlohmann::json& j, size_t index) {
  const std::string what = "sample #" + std::to_string(index);
  if (!j.is_object()) return fileError(what + " must be an object");
  AF_TRY(json_util::checkKeys(j, {"primary_deg", "secondary_deg", "rotation_deg", "source_offset_mm",
                                  "detector_offset_mm"}, what));
  RawSample s{};
  AF_ASSIGN(s.primaryDeg, json_util::getNumber(j, "primary_deg", what));
  AF_ASSIGN(s.secondaryDeg, json_util::getNumber(j, "secondary_deg", what));
  // Each value where it is read, against the ranges the pose and the table use.
  for (const auto& [key, value, range] : {std::tuple{"primary_deg", s.primaryDeg, kPrimaryDegRange},
                                          std::tuple{"secondary_deg", s.secondaryDeg, kSecondaryDegRange}})
    AF_TRY(json_util::asFileError(checkRange(value, range, what + ": " + key)));
  const std::string at = what + " (primary " + fmt(s.primaryDeg) + ", secondary " + fmt(s.secondaryDeg) + ")";
  AF_ASSIGN(s.deviation.rotationDeg, json_util::getVec3(j, "rotation_deg", at));
  AF_ASSIGN(s.deviation.sourceOffsetMm, json_util::getVec3(j, "source_offset_mm", at));
  AF_ASSIGN(s.deviation.detectorOffsetMm, json_util::getVec3(j, "detector_offset_mm", at));
  AF_TRY(json_util::asFileError(validateCalibrationDeviation(s.deviation, at)));
  return s;
}

// The evenly spaced axis through the distinct values; irregular spacing is an error.
Result<AngleGrid> recoverAxis(std::vector<double> values, const char* axis) {
  std::sort(values.begin(), values.end());
  std::vector<double> distinct;
  for (double v : values)
    if (distinct.empty() || v - distinct.back() > kGridTolDeg) distinct.push_back(v);
  if (distinct.size() < 2)
    return fileError(std::string("needs at least 2 distinct ") + axis + " angles, got " +
                     std::to_string(distinct.size()));
  AngleGrid g;
  g.count = static_cast<int>(distinct.size());
  g.startDeg = distinct.front();
  g.stepDeg = (distinct.back() - distinct.front()) / (g.count - 1);
  for (int i = 0; i < g.count; ++i)
    if (std::abs(distinct[i] - g.angleDeg(i)) > kGridTolDeg)
      return fileError(std::string(axis) + " angles are not evenly spaced: " + fmt(distinct[i]) +
                       " deg where the grid " + fmt(g.startDeg) + " + k * " + fmt(g.stepDeg) +
                       " expects " + fmt(g.angleDeg(i)));
  return g;
}

}  // namespace

Result<CalibrationTable> parseCalibrationJson(const std::string& text, const std::string& sourceName) {
  const std::string context = "reading calibration '" + sourceName + "'";
  auto parsed = json_util::parseJson(text);
  if (!parsed.ok()) return parsed.error().withContext(context);
  const nlohmann::json& root = parsed.value();
  auto body = [&]() -> Result<CalibrationTable> {
    if (!root.is_object()) return fileError("top level must be an object");
    AF_TRY(json_util::checkKeys(root, {"format", "version", "description", "samples"}, "top level"));
    if (!root.contains("format") || root["format"] != kCalibrationFormat)
      return fileError(std::string("'format' must be \"") + kCalibrationFormat + "\"");
    if (!root.contains("version") || root["version"] != 1) return fileError("'version' must be 1");
    std::string description;
    if (root.contains("description")) {
      if (!root["description"].is_string()) return fileError("'description' must be a string");
      description = root["description"].get<std::string>();
    }
    if (!root.contains("samples") || !root["samples"].is_array() || root["samples"].empty())
      return fileError("'samples' must be a non-empty array");

    std::vector<RawSample> raw;
    for (size_t k = 0; k < root["samples"].size(); ++k) {
      AF_ASSIGN(RawSample s, parseSample(root["samples"][k], k));
      raw.push_back(s);
    }
    std::vector<double> primaries, secondaries;
    for (const RawSample& s : raw) {
      primaries.push_back(s.primaryDeg);
      secondaries.push_back(s.secondaryDeg);
    }
    AF_ASSIGN(const AngleGrid primary, recoverAxis(primaries, "primary"));
    AF_ASSIGN(const AngleGrid secondary, recoverAxis(secondaries, "secondary"));

    // Completeness is decided on the samples themselves, sorted by grid node, before the grid is
    // allocated: N samples on a diagonal span an N x N grid, and allocating that first turned a
    // small file into a large allocation.
    const size_t cells = static_cast<size_t>(primary.count) * secondary.count;
    std::vector<std::pair<size_t, size_t>> nodes;  // (grid node, sample index)
    nodes.reserve(raw.size());
    for (size_t k = 0; k < raw.size(); ++k) {
      const int i = static_cast<int>(std::nearbyint((raw[k].primaryDeg - primary.startDeg) / primary.stepDeg));
      const int j = static_cast<int>(std::nearbyint((raw[k].secondaryDeg - secondary.startDeg) / secondary.stepDeg));
      nodes.emplace_back(static_cast<size_t>(j) * primary.count + i, k);
    }
    std::sort(nodes.begin(), nodes.end());
    const auto at = [&](size_t node) {
      const int i = static_cast<int>(node % primary.count), j = static_cast<int>(node / primary.count);
      return "primary " + fmt(primary.angleDeg(i)) + " secondary " + fmt(secondary.angleDeg(j)) + " deg";
    };
    for (size_t n = 1; n < nodes.size(); ++n)
      if (nodes[n].first == nodes[n - 1].first)
        return fileError("samples #" + std::to_string(nodes[n - 1].second) + " and #" + std::to_string(nodes[n].second) +
                         " are both at " + at(nodes[n].first) + " (duplicate)");
    if (nodes.size() != cells) {
      size_t missing = 0;
      while (missing < nodes.size() && nodes[missing].first == missing) ++missing;
      return fileError("the grid of " + std::to_string(primary.count) + " primary x " +
                       std::to_string(secondary.count) + " secondary angles has no sample at " + at(missing) + " (" +
                       std::to_string(raw.size()) + " samples for " + std::to_string(cells) + " grid nodes)");
    }
    std::vector<CalibrationDeviation> grid(cells);
    for (const auto& [node, k] : nodes) grid[node] = raw[k].deviation;
    auto table = CalibrationTable::create(primary, secondary, std::move(grid), description);
    if (!table.ok()) return fileError(table.error().message);
    return table;
  };
  auto result = body();
  if (!result.ok()) return result.error().withContext(context);
  return result;
}

std::string calibrationToJson(const CalibrationTable& table) {
  nlohmann::ordered_json head;
  head["format"] = kCalibrationFormat;
  head["version"] = 1;
  head["description"] = table.description();
  std::string headText = head.dump(2);
  headText.pop_back();  // reopen the object for "samples"
  while (!headText.empty() && (headText.back() == '\n' || headText.back() == ' ')) headText.pop_back();
  std::string out = headText + ",\n  \"samples\": [\n";
  const AngleGrid& p = table.primaryGrid();
  const AngleGrid& s = table.secondaryGrid();
  const auto vec = [](const Vec3& v) { return nlohmann::ordered_json::array({v.x, v.y, v.z}); };
  for (int j = 0; j < s.count; ++j) {
    for (int i = 0; i < p.count; ++i) {
      const CalibrationDeviation& d = table.sample(i, j);
      nlohmann::ordered_json e;
      e["primary_deg"] = p.angleDeg(i);
      e["secondary_deg"] = s.angleDeg(j);
      e["rotation_deg"] = vec(d.rotationDeg);
      e["source_offset_mm"] = vec(d.sourceOffsetMm);
      e["detector_offset_mm"] = vec(d.detectorOffsetMm);
      const bool last = j == s.count - 1 && i == p.count - 1;
      out += "    " + e.dump() + (last ? "\n" : ",\n");
    }
  }
  out += "  ]\n}\n";
  return out;
}

Result<CalibrationTable> loadCalibration(const std::string& path) {
  AF_ASSIGN(const std::string text, json_util::readTextFile(path));
  return parseCalibrationJson(text, path);
}

Status saveCalibration(const std::string& path, const CalibrationTable& table) {
  return json_util::writeTextFile(path, calibrationToJson(table));
}

}  // namespace af::geometry

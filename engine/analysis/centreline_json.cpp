#include "analysis/centreline_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/read_faults.h"
#include "io/file_util.h"
#include "io/output_file.h"

namespace af::analysis {

namespace {

nlohmann::json point(const Vec3& p) { return nlohmann::json::array({p.x, p.y, p.z}); }

Error invalid(const std::string& what, const std::string& problem) {
  return makeError(ErrorCode::InvalidFile, what + ": " + problem);
}

Result<double> finiteNumber(const nlohmann::json& v, const std::string& what, const std::string& field) {
  if (!v.is_number()) return invalid(what, field + " is not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) return invalid(what, field + " is not finite");
  return x;
}

Result<Vec3> point3(const nlohmann::json& v, const std::string& what, const std::string& field) {
  if (!v.is_array() || v.size() != 3) return invalid(what, field + " must be an array of 3 numbers [x, y, z]");
  Vec3 p(0.0);
  for (size_t a = 0; a < 3; ++a) {
    AF_ASSIGN(p[int(a)], finiteNumber(v[a], what, field + "[" + std::to_string(a) + "]"));
  }
  return p;
}

Result<int64_t> integer(const nlohmann::json& obj, const char* key, const std::string& what, const std::string& field) {
  if (!obj.contains(key)) return invalid(what, field + " has no \"" + key + "\"");
  const nlohmann::json& v = obj[key];
  if (!v.is_number_integer()) return invalid(what, field + "." + key + " is not an integer");
  return v.get<int64_t>();
}

const nlohmann::json* arrayField(const nlohmann::json& obj, const char* key) {
  return obj.contains(key) && obj[key].is_array() ? &obj[key] : nullptr;
}

}  // namespace

nlohmann::json centrelinesJson(const CentrelineGraph& g) {
  nlohmann::json nodes = nlohmann::json::array(), segments = nlohmann::json::array();
  for (const CentrelineNode& n : g.nodes)
    nodes.push_back({{"id", n.id}, {"kind", nodeKindName(n.kind)}, {"point_mm", point(n.pointMm)}});
  for (const CentrelineSegment& s : g.segments) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Vec3& p : s.pointsMm) pts.push_back(point(p));
    segments.push_back({{"id", s.id}, {"from_node", s.fromNode}, {"to_node", s.toNode}, {"points_mm", pts}, {"radius_mm", s.radiusMm}});
  }
  nlohmann::json doc;
  doc["format"] = kCentrelineFormat;
  doc["version"] = kCentrelineVersion;
  doc["nodes"] = nodes;
  doc["segments"] = segments;
  return doc;
}

Status writeCentrelines(const CentrelineGraph& graph, const std::string& path) {
  return io::writeFileAtomically(path, centrelinesJson(graph).dump() + "\n");
}

Result<CentrelineGraph> centrelinesFromJson(const nlohmann::json& doc, const std::string& what) {
  if (!doc.is_object()) return invalid(what, "the top level is not a JSON object");
  if (!doc.contains("format") || !doc["format"].is_string() || doc["format"].get<std::string>() != kCentrelineFormat)
    return invalid(what, std::string("\"format\" must be \"") + kCentrelineFormat + "\"");
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int64_t>() != kCentrelineVersion)
    return invalid(what, "\"version\" must be " + std::to_string(kCentrelineVersion));
  const nlohmann::json* nodes = arrayField(doc, "nodes");
  const nlohmann::json* segments = arrayField(doc, "segments");
  if (!nodes) return invalid(what, "\"nodes\" must be an array");
  if (!segments) return invalid(what, "\"segments\" must be an array");
  CentrelineGraph g;
  for (size_t i = 0; i < nodes->size(); ++i) {
    const std::string field = "nodes[" + std::to_string(i) + "]";
    const nlohmann::json& n = (*nodes)[i];
    if (!n.is_object()) return invalid(what, field + " is not an object");
    AF_ASSIGN(const int64_t id, integer(n, "id", what, field));
    if (id != int64_t(i)) return invalid(what, field + ".id is " + std::to_string(id) + ", expected " + std::to_string(i));
    CentrelineNode node;
    node.id = int(i);
    if (!n.contains("kind") || !n["kind"].is_string()) return invalid(what, field + ".kind must be \"branch\" or \"end\"");
    const std::string kind = n["kind"].get<std::string>();
    if (kind == "branch") node.kind = NodeKind::Branch;
    else if (kind == "end") node.kind = NodeKind::End;
    else return invalid(what, field + ".kind is \"" + kind + "\", expected \"branch\" or \"end\"");
    if (!n.contains("point_mm")) return invalid(what, field + " has no \"point_mm\"");
    AF_ASSIGN(node.pointMm, point3(n["point_mm"], what, field + ".point_mm"));
    g.nodes.push_back(node);
  }
  for (size_t i = 0; i < segments->size(); ++i) {
    const std::string field = "segments[" + std::to_string(i) + "]";
    const nlohmann::json& s = (*segments)[i];
    if (!s.is_object()) return invalid(what, field + " is not an object");
    AF_ASSIGN(const int64_t id, integer(s, "id", what, field));
    if (id != int64_t(i)) return invalid(what, field + ".id is " + std::to_string(id) + ", expected " + std::to_string(i));
    CentrelineSegment seg;
    seg.id = int(i);
    AF_ASSIGN(const int64_t from, integer(s, "from_node", what, field));
    AF_ASSIGN(const int64_t to, integer(s, "to_node", what, field));
    for (const int64_t node : {from, to})
      if (node < 0 || node >= int64_t(g.nodes.size()))
        return invalid(what, field + " refers to node " + std::to_string(node) + ", which does not exist (" +
                                 std::to_string(g.nodes.size()) + " nodes)");
    seg.fromNode = int(from);
    seg.toNode = int(to);
    const nlohmann::json* pts = arrayField(s, "points_mm");
    const nlohmann::json* radii = arrayField(s, "radius_mm");
    if (!pts) return invalid(what, field + ".points_mm must be an array of [x, y, z]");
    if (!radii) return invalid(what, field + ".radius_mm must be an array of numbers");
    if (pts->size() < 2) return invalid(what, field + ".points_mm has " + std::to_string(pts->size()) + " points; a segment needs at least 2");
    if (radii->size() != pts->size())
      return invalid(what, field + ".radius_mm has " + std::to_string(radii->size()) + " entries but points_mm has " +
                               std::to_string(pts->size()));
    for (size_t p = 0; p < pts->size(); ++p) {
      AF_ASSIGN(const Vec3 q, point3((*pts)[p], what, field + ".points_mm[" + std::to_string(p) + "]"));
      seg.pointsMm.push_back(q);
      AF_ASSIGN(const double r, finiteNumber((*radii)[p], what, field + ".radius_mm[" + std::to_string(p) + "]"));
      if (r < 0.0) return invalid(what, field + ".radius_mm[" + std::to_string(p) + "] is negative");
      seg.radiusMm.push_back(r);
    }
    g.segments.push_back(std::move(seg));
  }
  return g;
}

Result<CentrelineGraph> readCentrelines(const std::string& path) {
  const std::string what = "centrelines file '" + path + "'";
  AF_TRY(io::checkInputFile(path, "centrelines file"));
  AF_ASSIGN(const uint64_t size, io::fileSizeBytes(path));
  if (size > kMaxCentrelineFileBytes)
    return invalid(what, "is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(kMaxCentrelineFileBytes));
  AF_TRY(checkInjectedReadFault(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::IoError, "cannot open " + what);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return makeError(ErrorCode::IoError, "cannot read " + what);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    return invalid(what, std::string("is not valid JSON: ") + e.what());
  }
  return centrelinesFromJson(doc, what);
}

}  // namespace af::analysis

// The centrelines file: the vessel tree's centreline graph for the angioscopy fly-through and
// other tools. World mm, in the analysed volume's world frame (patient RAS as the volume
// readers give it). Exactly this shape:
//
//   {"format": "angiofuse-centrelines", "version": 1,
//    "nodes": [{"id": 0, "kind": "branch" | "end", "point_mm": [x, y, z]}, ...],
//    "segments": [{"id": 0, "from_node": 0, "to_node": 1,
//                  "points_mm": [[x, y, z], ...], "radius_mm": [r, ...]}, ...]}
//
// Node and segment ids are their positions in their arrays (0, 1, 2, ...). A segment has at
// least two points, its first point is its from_node's point and its last its to_node's;
// radius_mm (the lumen radius, half the mean diameter in the normal plane) has one entry per
// point. Within a connected piece of the tree, segments run away from the piece's root.
//
// The reader refuses (InvalidFile naming the file and the field): not a regular file, more than
// kMaxCentrelineFileBytes, not JSON, another format or version, a missing or mistyped field,
// a non-finite number, a negative radius, ids out of order, a node id that does not exist,
// fewer than two points, and radius_mm and points_mm of different lengths.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/centreline_graph.h"
#include "core/result.h"

namespace af::analysis {

constexpr const char* kCentrelineFormat = "angiofuse-centrelines";
constexpr int kCentrelineVersion = 1;
constexpr uint64_t kMaxCentrelineFileBytes = uint64_t(256) << 20;

nlohmann::json centrelinesJson(const CentrelineGraph& graph);
// Written atomically (io/output_file.h): a failed write leaves nothing that looks valid.
Status writeCentrelines(const CentrelineGraph& graph, const std::string& path);
Result<CentrelineGraph> centrelinesFromJson(const nlohmann::json& doc, const std::string& what);
Result<CentrelineGraph> readCentrelines(const std::string& path);

}  // namespace af::analysis

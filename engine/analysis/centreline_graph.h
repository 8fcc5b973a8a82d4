// The centreline graph of a vessel tree, in world mm (the volume's world frame: patient RAS as
// the readers give it). Nodes are branch points (three or more segments meet) and end points;
// a segment is a polyline from one node to another with the lumen radius at each point. Within
// each connected vessel piece the segments run away from its root (the first end found), so a
// segment's from_node is its proximal end as the graph was traced.
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace af::analysis {

enum class NodeKind { Branch, End };

struct CentrelineNode {
  int id = 0;
  NodeKind kind = NodeKind::End;
  Vec3 pointMm{0.0};
};

struct CentrelineSegment {
  int id = 0;
  int fromNode = 0, toNode = 0;
  std::vector<Vec3> pointsMm;   // >= 2 points; the first is fromNode's point, the last toNode's
  std::vector<double> radiusMm; // one per point
};

struct CentrelineGraph {
  std::vector<CentrelineNode> nodes;       // nodes[i].id == i
  std::vector<CentrelineSegment> segments; // segments[i].id == i
};

const char* nodeKindName(NodeKind kind);
double segmentLengthMm(const CentrelineSegment& segment);

}  // namespace af::analysis

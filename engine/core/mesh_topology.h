// Topology and measures of an indexed triangle mesh: the checks that a segmentation surface is
// a closed, manifold, consistently oriented boundary of a solid (watertight), and its area and
// enclosed volume. Used by the tests, the `segment` command's report and the decimation checks.
#pragma once

#include <cstdint>

#include "core/mesh.h"

namespace af {

struct MeshTopology {
  int64_t vertices = 0;              // referenced by at least one triangle
  int64_t unreferencedVertices = 0;
  int64_t edges = 0;                 // distinct undirected edges
  int64_t triangles = 0;
  int64_t boundaryEdges = 0;         // used by exactly one triangle
  int64_t nonManifoldEdges = 0;      // used by three or more triangles
  int64_t misorientedEdges = 0;      // used by two triangles in the same direction
  int64_t nonManifoldVertices = 0;   // incident triangles do not form a single fan
  int64_t degenerateTriangles = 0;   // a repeated vertex index
  int64_t components = 0;            // connected through shared vertices
  int64_t eulerCharacteristic = 0;   // V - E + F (referenced vertices only)

  // Every edge shared by exactly two triangles, every vertex a single fan, no degenerate index.
  bool watertight() const {
    return boundaryEdges == 0 && nonManifoldEdges == 0 && nonManifoldVertices == 0 && degenerateTriangles == 0;
  }
  // Every edge used once in each direction (implies a closed, orientable surface).
  bool consistentlyOriented() const { return watertight() && misorientedEdges == 0; }
};

MeshTopology analyzeTopology(const Mesh& mesh);

double surfaceAreaMm2(const Mesh& mesh);
// Signed volume by the divergence theorem: positive when the triangles face outward.
double enclosedVolumeMm3(const Mesh& mesh);

// Connected component (through shared vertices) of every vertex, numbered 0.. in order of the
// lowest vertex index; returns the number of components.
int64_t vertexComponents(const Mesh& mesh, std::vector<int32_t>& componentOfVertex);

}  // namespace af

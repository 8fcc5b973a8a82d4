// Decimation to a triangle budget by quadric-error edge collapse (Garland & Heckbert 1997),
// restricted to collapses that keep a closed manifold mesh closed and manifold: the edge must
// be shared by exactly two triangles, the link condition must hold (the endpoints' common
// neighbours are exactly the two opposite vertices), no vertex may drop below degree 3, and no
// remaining triangle may flip or degenerate. Topology (genus, components) is therefore kept, so
// a watertight vessel mesh stays watertight. Single-threaded and deterministic (ties broken by
// vertex ids); normals are recomputed from the result.
#pragma once

#include <cstdint>

#include "core/mesh.h"

namespace af::seg {

struct DecimationOptions {
  int64_t maxTriangles = 0;       // the budget; the mesh is left unchanged when already within it
  double minNormalCosine = 0.2;   // a collapse may not turn a triangle's normal by more than this
};

struct DecimationStats {
  int64_t trianglesBefore = 0, trianglesAfter = 0;
  int64_t collapses = 0;
  bool budgetReached = false;     // false when no further collapse was valid
};

// Errors: a budget below 4 triangles, an invalid mesh.
Result<DecimationStats> decimateToBudget(Mesh& mesh, const DecimationOptions& options);

}  // namespace af::seg

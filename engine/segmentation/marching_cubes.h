// Iso-surface extraction: marching cubes with a generated, topologically consistent case table
// (segmentation/mc_case_table.h) and the asymptotic decider on ambiguous faces, organised like
// flying edges: per-row inside bitmasks, a counting pass, a prefix sum and a filling pass, so
// vertices are welded by construction (one per crossed grid edge, no hash map) and numbered in
// a fixed grid order: the mesh is bit-identical for any thread count.
//
// Inside is `physical value >= isoValue` (and mask != 0 when a mask is given). The grid is
// treated as padded with outside voxels, so surfaces touching the border close on the grid's
// outer voxel faces (half a voxel beyond the last centres) and the mesh is always watertight.
// Edges whose outside end is a pad or a masked-out voxel at or above the iso-value get their
// vertex at the edge midpoint. Positions are worldFromVoxel applied to the interpolated voxel
// position; normals are the negated central-difference gradient of the physical field carried
// to world by the inverse transpose; a mirroring worldFromVoxel reverses the winding, so
// triangles always face outward (positive enclosed volume).
#pragma once

#include "core/mesh.h"
#include "core/volume.h"

namespace af::seg {

struct IsoSurfaceOptions {
  int threads = 0;                 // 0: hardware concurrency
  bool computeNormals = true;
  const Volume* mask = nullptr;    // optional uint8 on the same grid; 0 = outside whatever the value
};

// Any voxel type. No voxel inside gives a valid, empty mesh. Errors: empty volume, non-finite iso-value, bad mask,
// more than 2^32 vertices.
Result<Mesh> extractIsoSurface(const Volume& volume, double isoValue, const IsoSurfaceOptions& options = {});

}  // namespace af::seg

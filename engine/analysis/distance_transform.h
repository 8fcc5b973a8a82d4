// Distance from each voxel of a binary mask to the nearest voxel centre outside it, in mm,
// computed only where the mask is (a vessel tree is a few per cent of a 3DRA volume, so a
// full-grid transform would spend its time on background): nearest-outside-site propagation
// (Danielsson's vector propagation over the 26 neighbours, the sites carried as voxel indices):
// the voxels next to the outside start with their nearest outside neighbour, and a breadth-first
// queue passes each voxel's site on to its neighbours while that brings them closer. Exact for
// the distances that matter here (the lumen's depth); vector propagation can be off by a small
// fraction of a voxel at a few voxels where sites compete (Danielsson 1980), which is below what
// the centreline uses the distance for (keeping paths central, sizing invalidation balls).
// Beyond the grid counts as inside (a vessel leaving the field of view goes on). The order of
// work is fixed, so the result does not depend on anything but the mask.
#pragma once

#include <cstdint>
#include <vector>

#include "core/volume.h"

namespace af::analysis {

// The mask as its voxels' grid indices (`voxels`) and a grid-wide index (`index[v]` is v's
// position in `voxels`, -1 outside the mask, -2 beyond the image: not outside). The grid must
// have a layer of non-mask voxels all round (the caller pads it), so neighbours always exist. Returns the distance (mm) for each entry of
// `voxels`; +inf where no outside voxel exists in the grid.
std::vector<float> distanceToBackgroundMm(const std::vector<int64_t>& voxels, const std::vector<int32_t>& index,
                                          const Dims3& dims, const Vec3& spacingMm);

}  // namespace af::analysis

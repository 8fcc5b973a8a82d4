// Voxel connectivity (6, 18 or 26 neighbours) and connected-component labelling of a uint8
// mask, shared by the hysteresis segmentation and the tests.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/volume.h"

namespace af::seg {

enum class Connectivity : int { Faces6 = 6, Edges18 = 18, Corners26 = 26 };

Result<Connectivity> connectivityFromCount(int neighbours);  // 6, 18 or 26

// Neighbour offsets (di, dj, dk) of a connectivity, without (0, 0, 0).
std::vector<std::array<int, 3>> neighbourOffsets(Connectivity connectivity);

struct ComponentLabels {
  std::vector<uint32_t> labelOf;  // per voxel: 0 outside the mask, else component 1..count
  std::vector<int64_t> sizes;     // voxels of component c at sizes[c - 1]
  int64_t count() const { return int64_t(sizes.size()); }
  int64_t largest() const;        // label of the largest component (0 when none)
};

// Components of the non-zero voxels, numbered in order of their first voxel (linear index).
Result<ComponentLabels> connectedComponents(const Volume& mask, Connectivity connectivity);

namespace detail {
// Breadth-first flood over `state` from the voxels in `queue` (already marked `mark`): every
// neighbour whose state is `from` becomes `mark` and is appended. Returns the voxels visited.
void floodFill(uint8_t* state, const Dims3& dims, Connectivity connectivity, uint8_t from, uint8_t mark,
               std::vector<uint32_t>& queue);
}  // namespace detail

}  // namespace af::seg

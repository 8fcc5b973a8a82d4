// Multi-resolution pyramid for coarse-to-fine registration. Level 0 is the input; level l+1
// averages 2x2x2 blocks of level l (a box filter: it removes the detail that would alias at the
// coarser spacing, and keeps values inside the input's range, so the histogram ranges of the
// full-resolution volume stay valid at every level). The world placement is preserved: a coarse
// voxel's centre is the mean of its block's centres, so coarse and fine volumes overlay exactly.
#pragma once

#include <vector>

#include "core/volume.h"

namespace af::registration {

// Halves each axis with more than one voxel (odd sizes round up; the last block averages the
// voxels it has). Same voxel type and rescale as the input.
Result<Volume> downsampleByTwo(const Volume& volume);

// Levels [0, levelCount): level 0 shares nothing with the input (a copy), deeper levels are
// successive halvings.
Result<std::vector<Volume>> buildPyramid(const Volume& volume, int levelCount);

// Levels so that the coarsest grid keeps at least minVoxelsPerAxis voxels along its smallest
// axis (at least 1, at most maxLevels).
int automaticLevelCount(const Dims3& fixedDims, const Dims3& movingDims, int minVoxelsPerAxis = 24,
                        int maxLevels = 4);

}  // namespace af::registration

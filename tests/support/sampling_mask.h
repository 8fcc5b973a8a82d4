// A sampling mask for the masked-registration tests (unit and GPU): on v's grid, the ball of
// radiusVoxels about centreVoxel plus the scattered voxels with (7 i + 13 j + 29 k) % scatterModulus
// == 0, so that the sampled points are a minority of the lattice and not one contiguous block.
#pragma once

#include "core/volume.h"

namespace af::test {

Volume ballMask(const Volume& v, const Vec3& centreVoxel, double radiusVoxels, int scatterModulus);

}  // namespace af::test

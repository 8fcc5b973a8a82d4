// CPU reference sampling in double precision. These define what the GPU kernels must compute:
// trilinear interpolation with clamp-to-edge, exactly as a VK_FILTER_LINEAR sampler with
// VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE addresses texels (texel centres at (i + 0.5) / n).
#pragma once

#include "core/volume.h"

namespace af {

// Physical value at a continuous voxel coordinate (voxel centres at integers).
double sampleTrilinear(const Volume& volume, const Vec3& voxel);
// True when the voxel coordinate lies inside the grid's outer faces [-0.5, n - 0.5].
bool insideGrid(const Dims3& dims, const Vec3& voxel);

// Intersects the ray origin + t * direction with the box [boxMin, boxMax]; returns false when
// it misses. tEnter/tExit bound the inside segment (tEnter may be negative).
bool intersectBox(const Vec3& origin, const Vec3& direction, const Vec3& boxMin, const Vec3& boxMax,
                  double& tEnter, double& tExit);

}  // namespace af

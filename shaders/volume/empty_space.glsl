// The empty-space grid (render/volume/empty_space_grid.h): per brick of AF_BRICK_SIZE^3 voxels
// the physical min and max over the brick and a margin of AF_BRICK_MARGIN voxels, and whether
// the current classification makes anything in it visible. Ray marchers ask which brick a
// sample lies in and where the ray leaves that brick, and jump there when it cannot contribute.
#ifndef AF_VOLUME_EMPTY_SPACE_GLSL
#define AF_VOLUME_EMPTY_SPACE_GLSL
#include "shared/volume_render.h"

struct Brick {
  float minValue;
  float maxValue;
  float visible;  // 1: some value in [min, max] has extinction under the transfer function
  float pad;
};

// Brick of a voxel coordinate; bricks tile [-1/2, n - 1/2) from voxel 0 on.
ivec3 brickOf(vec3 voxel, ivec3 brickCount) {
  return clamp(ivec3(floor((voxel + 0.5) / float(AF_BRICK_SIZE))), ivec3(0), brickCount - 1);
}

int brickIndex(ivec3 b, ivec3 brickCount) { return b.x + brickCount.x * (b.y + brickCount.y * b.z); }

// The ray parameter where o + t d (voxel coordinates) leaves brick b.
float brickExit(vec3 o, vec3 d, ivec3 b) {
  const vec3 lo = vec3(b * AF_BRICK_SIZE) - 0.5, hi = lo + float(AF_BRICK_SIZE);
  float tExit = 3.4e38;
  for (int a = 0; a < 3; ++a)
    if (d[a] != 0.0) tExit = min(tExit, ((d[a] > 0.0 ? hi[a] : lo[a]) - o[a]) / d[a]);
  return tExit;
}

#endif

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
  float visible;   // 1: the brick can contribute under the mode (brick_visibility.comp)
  float distance;  // Chebyshev distance in bricks to the nearest visible brick (0: visible)
};

// Brick of a voxel coordinate; bricks tile [-1/2, n - 1/2) from voxel 0 on.
ivec3 brickOf(vec3 voxel, ivec3 brickCount) {
  return clamp(ivec3(floor((voxel + 0.5) / float(AF_BRICK_SIZE))), ivec3(0), brickCount - 1);
}

int brickIndex(ivec3 b, ivec3 brickCount) { return b.x + brickCount.x * (b.y + brickCount.y * b.z); }

// The ray parameter where o + t d (voxel coordinates) leaves the cube of bricks within
// Chebyshev radius r of brick b (r = 0: the brick itself).
float brickExit(vec3 o, vec3 d, ivec3 b, int r) {
  const vec3 lo = vec3((b - r) * AF_BRICK_SIZE) - 0.5, hi = vec3((b + r + 1) * AF_BRICK_SIZE) - 0.5;
  const vec3 bound = mix(lo, hi, greaterThan(d, vec3(0.0)));
  const vec3 safe = mix(d, vec3(1.0), equal(d, vec3(0.0)));
  const vec3 ts = mix((bound - o) / safe, vec3(3.4e38), equal(d, vec3(0.0)));
  return min(ts.x, min(ts.y, ts.z));
}

#endif

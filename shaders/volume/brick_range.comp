#version 460
// The empty-space grid's value ranges: per brick of AF_BRICK_SIZE^3 voxels, the physical min
// and max over the brick and AF_BRICK_MARGIN voxels around it (clamped to the grid), from the
// block ranges of block_range.comp (blocks of the margin's size tile the brick and its margin
// exactly). One invocation per brick; run when the volume changes.
#extension GL_GOOGLE_include_directive : require
#include "volume/empty_space.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0, std430) readonly buffer Blocks { vec2 blocks[]; };
layout(binding = 1, std430) buffer Bricks { Brick bricks[]; };
layout(push_constant) uniform Push {
  ivec4 brickCount;  // xyz
  ivec4 blockCount;  // xyz
  vec4 valueMap;     // x, y: physical = texel * x + y
} p;

const int kBlocksPerBrick = AF_BRICK_SIZE / AF_BRICK_MARGIN;

void main() {
  const ivec3 b = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(b, p.brickCount.xyz))) return;
  const ivec3 n = p.blockCount.xyz;
  const ivec3 lo = max(b * kBlocksPerBrick - 1, ivec3(0));
  const ivec3 hi = min((b + 1) * kBlocksPerBrick, n - 1);
  float vMin = 3.4e38, vMax = -3.4e38;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const vec2 r = blocks[x + n.x * (y + n.y * z)];
        vMin = min(vMin, r.x);
        vMax = max(vMax, r.y);
      }
  // A negative rescale slope swaps the ends.
  const float a = vMin * p.valueMap.x + p.valueMap.y, c = vMax * p.valueMap.x + p.valueMap.y;
  const int i = brickIndex(b, p.brickCount.xyz);
  bricks[i].minValue = min(a, c);
  bricks[i].maxValue = max(a, c);
  bricks[i].visible = 1.0;
  bricks[i].distance = 0.0;
}

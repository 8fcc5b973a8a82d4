#version 460
// First stage of the empty-space grid's ranges: the texel min and max of every block of
// AF_BRICK_MARGIN^3 voxels, each voxel read once. brick_range.comp then combines the blocks of a
// brick and its margin (the margin is one block), so the whole build reads every voxel once
// instead of ((size + 2 margin) / size)^3 times.
#extension GL_GOOGLE_include_directive : require
#include "shared/volume_render.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1, std430) writeonly buffer Blocks { vec2 blocks[]; };  // texel (min, max)
layout(push_constant) uniform Push {
  ivec4 blockCount;  // xyz
} p;

void main() {
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, p.blockCount.xyz))) return;
  const ivec3 size = textureSize(volumeTex, 0);
  const ivec3 lo = c * AF_BRICK_MARGIN, hi = min(lo + AF_BRICK_MARGIN, size) - 1;
  float vMin = 3.4e38, vMax = -3.4e38;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const float v = texelFetch(volumeTex, ivec3(x, y, z), 0).r;
        vMin = min(vMin, v);
        vMax = max(vMax, v);
      }
  blocks[c.x + p.blockCount.x * (c.y + p.blockCount.y * c.z)] = vec2(vMin, vMax);
}

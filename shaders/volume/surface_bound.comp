#version 460
// The iso search's bounds (render/volume/empty_space_grid.h, recordSurfaceBound): per block c of
// AF_BRICK_MARGIN^3 voxels, over the blocks c-1..c+1 on each axis, the largest physical value
// (from block_range.comp's texel ranges) and the largest physical neighbour difference (from
// block_gradient.comp). A trilinear or nearest sample within one voxel of a point in block c
// reads only voxels of those blocks, so raycast.comp can tell from one read at a segment's
// midpoint that the field cannot reach the iso value on it, or how fast it can rise there.
// Run for iso rendering with the search between samples, once per volume.
#extension GL_GOOGLE_include_directive : require
#include "shared/volume_render.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0, std430) readonly buffer Blocks { vec2 blocks[]; };         // texel (min, max)
layout(binding = 1, std430) readonly buffer Gradients { float gradients[]; };  // texel units
layout(binding = 2, std430) writeonly buffer Bound { vec2 bound[]; };          // physical (max, slope)
layout(push_constant) uniform Push {
  ivec4 blockCount;  // xyz
  vec4 valueMap;     // x, y: physical = texel * x + y
} p;

void main() {
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  const ivec3 n = p.blockCount.xyz;
  if (any(greaterThanEqual(c, n))) return;
  const ivec3 lo = max(c - 1, ivec3(0)), hi = min(c + 1, n - 1);
  float vMin = 3.4e38, vMax = -3.4e38, g = 0.0;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const int i = x + n.x * (y + n.y * z);
        vMin = min(vMin, blocks[i].x);
        vMax = max(vMax, blocks[i].y);
        g = max(g, gradients[i]);
      }
  // A negative rescale slope makes the smallest texel the largest value.
  const float top = max(vMin * p.valueMap.x + p.valueMap.y, vMax * p.valueMap.x + p.valueMap.y);
  bound[c.x + n.x * (c.y + n.y * c.z)] = vec2(top, g * abs(p.valueMap.x));
}

#version 460
// The empty-space grid's value ranges: per brick of AF_BRICK_SIZE^3 voxels, the physical min
// and max over the brick and AF_BRICK_MARGIN voxels around it (clamped to the grid), read with
// texelFetch so no filtering is involved. One invocation per brick; run when the volume changes.
#extension GL_GOOGLE_include_directive : require
#include "volume/empty_space.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1, std430) buffer Bricks { Brick bricks[]; };
layout(push_constant) uniform Push {
  ivec4 brickCount;  // xyz
  vec4 valueMap;     // x, y: physical = texel * x + y
} p;

void main() {
  const ivec3 b = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(b, p.brickCount.xyz))) return;
  const ivec3 size = textureSize(volumeTex, 0);
  const ivec3 lo = max(b * AF_BRICK_SIZE - AF_BRICK_MARGIN, ivec3(0));
  const ivec3 hi = min((b + 1) * AF_BRICK_SIZE - 1 + AF_BRICK_MARGIN, size - 1);
  float vMin = 3.4e38, vMax = -3.4e38;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const float v = texelFetch(volumeTex, ivec3(x, y, z), 0).r;
        vMin = min(vMin, v);
        vMax = max(vMax, v);
      }
  // A negative rescale slope swaps the ends.
  const float a = vMin * p.valueMap.x + p.valueMap.y, c = vMax * p.valueMap.x + p.valueMap.y;
  const int i = brickIndex(b, p.brickCount.xyz);
  bricks[i].minValue = min(a, c);
  bricks[i].maxValue = max(a, c);
  bricks[i].visible = 1.0;
  bricks[i].distance = 0.0;
}

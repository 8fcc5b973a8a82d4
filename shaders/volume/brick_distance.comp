#version 460
// One pass of the empty-space distance: distance(b) = min(distance(b), 1 + the smallest
// distance among its 26 neighbours). After n passes every brick holds its Chebyshev distance
// (in bricks) to the nearest visible brick, capped at n + 1: the cube of bricks within
// distance - 1 of it is empty, so a ray may jump to where it leaves that cube. Ping-pongs
// between two buffers (a pass reads the previous one only).
#extension GL_GOOGLE_include_directive : require
#include "volume/empty_space.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0, std430) readonly buffer Source { Brick source[]; };
layout(binding = 1, std430) writeonly buffer Target { Brick target[]; };
layout(push_constant) uniform Push {
  ivec4 brickCount;  // xyz
} p;

void main() {
  const ivec3 b = ivec3(gl_GlobalInvocationID);
  const ivec3 n = p.brickCount.xyz;
  if (any(greaterThanEqual(b, n))) return;
  const int i = brickIndex(b, n);
  Brick self = source[i];
  float d = self.distance;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) {
        const ivec3 q = b + ivec3(x, y, z);
        if (any(lessThan(q, ivec3(0))) || any(greaterThanEqual(q, n))) continue;
        d = min(d, source[brickIndex(q, n)].distance + 1.0);
      }
  self.distance = d;
  target[i] = self;
}

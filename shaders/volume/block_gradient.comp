#version 460
// The iso search's Lipschitz constants, first stage: per block of AF_BRICK_MARGIN^3 voxels, the
// largest texel difference |v(x + e_i) - v(x)| over its voxels x and the three axes (a pair
// reaching past the block's far faces included). surface_bound.comp takes the largest over a
// block's neighbourhood: along each axis the trilinear field's slope is an interpolation of
// such differences, so it bounds how fast the field can rise between two samples.
#extension GL_GOOGLE_include_directive : require
#include "shared/volume_render.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1, std430) writeonly buffer Gradients { float gradients[]; };  // texel units
layout(push_constant) uniform Push {
  ivec4 blockCount;  // xyz
} p;

void main() {
  const ivec3 c = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(c, p.blockCount.xyz))) return;
  const ivec3 size = textureSize(volumeTex, 0);
  const ivec3 lo = c * AF_BRICK_MARGIN, hi = min(lo + AF_BRICK_MARGIN, size) - 1;
  float g = 0.0;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const ivec3 v = ivec3(x, y, z);
        const float here = texelFetch(volumeTex, v, 0).r;
        if (x + 1 < size.x) g = max(g, abs(texelFetch(volumeTex, v + ivec3(1, 0, 0), 0).r - here));
        if (y + 1 < size.y) g = max(g, abs(texelFetch(volumeTex, v + ivec3(0, 1, 0), 0).r - here));
        if (z + 1 < size.z) g = max(g, abs(texelFetch(volumeTex, v + ivec3(0, 0, 1), 0).r - here));
      }
  gradients[c.x + p.blockCount.x * (c.y + p.blockCount.y * c.z)] = g;
}

#version 460
// One axis of the separable Chebyshev (L-infinity) distance transform of the empty-space grid
// (Meijster et al.'s decomposition; for the maximum norm each pass is a 1-D min-max filter):
//   pass x: d1(b) = min over |k| <= R with b + k x visible of |k|
//   pass y: d2(b) = min over |k| <= R of max(|k|, d1(b + k y)), then z likewise,
// capped at R + 1. Three passes give every brick its distance in bricks to the nearest visible
// brick: the cube of bricks within distance - 1 of it is empty, so a ray may jump to where it
// leaves that cube.
#extension GL_GOOGLE_include_directive : require
#include "volume/empty_space.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0, std430) readonly buffer Source { Brick source[]; };
layout(binding = 1, std430) writeonly buffer Target { Brick target[]; };
layout(push_constant) uniform Push {
  ivec4 brickCount;  // xyz; w: axis of this pass (0, 1, 2)
  ivec4 radius;      // x: R
} p;

void main() {
  const ivec3 b = ivec3(gl_GlobalInvocationID);
  const ivec3 n = p.brickCount.xyz;
  if (any(greaterThanEqual(b, n))) return;
  const int axis = p.brickCount.w, r = p.radius.x;
  ivec3 step = ivec3(0);
  step[axis] = 1;
  Brick self = source[brickIndex(b, n)];
  float d = float(r + 1);
  for (int k = -r; k <= r; ++k) {
    const ivec3 q = b + k * step;
    if (q[axis] < 0 || q[axis] >= n[axis]) continue;
    const Brick other = source[brickIndex(q, n)];
    const float dq = axis == 0 ? (other.visible > 0.5 ? 0.0 : float(r + 1)) : other.distance;
    d = min(d, max(float(abs(k)), dq));
  }
  self.distance = d;
  target[brickIndex(b, n)] = self;
}

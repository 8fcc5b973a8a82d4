#version 460
// Marks the bricks whose value range has any extinction under the current transfer function
// (render/volume/transfer_tables.h, visibilityPrefix: one subtraction per brick). Run when the
// transfer function or the volume changes; the ranges stay.
#extension GL_GOOGLE_include_directive : require
#include "volume/empty_space.glsl"

layout(local_size_x = 64) in;
layout(binding = 0, std430) buffer Bricks { Brick bricks[]; };
layout(binding = 1, std430) readonly buffer Prefix { uint prefix[]; };
layout(push_constant) uniform Push {
  vec4 tfMap;  // x, y: tf coordinate u = (physical - x) * y; z: table entries; w: total bricks
} p;

void main() {
  const int i = int(gl_GlobalInvocationID.x);
  if (i >= int(p.tfMap.w)) return;
  const int n = int(p.tfMap.z);
  const float uLow = clamp((bricks[i].minValue - p.tfMap.x) * p.tfMap.y, 0.0, 1.0);
  const float uHigh = clamp((bricks[i].maxValue - p.tfMap.x) * p.tfMap.y, 0.0, 1.0);
  // One entry more on each side than the exact range needs: float rounding of the coordinate
  // may then only mark a brick visible, never hide one.
  const int a = clamp(int(floor(uLow * float(n - 1))) - 1, 0, n - 1);
  const int b = clamp(int(ceil(uHigh * float(n - 1))) + 1, 0, n - 1);
  const uint count = prefix[b] - (a > 0 ? prefix[a - 1] : 0u);
  bricks[i].visible = count > 0u ? 1.0 : 0.0;
}

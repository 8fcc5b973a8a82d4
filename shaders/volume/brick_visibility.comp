#version 460
// Marks the bricks that can contribute under the current mode, independently of any ray's
// state: DVR, the bricks whose value range has extinction under the transfer function
// (render/volume/transfer_tables.h, visibilityPrefix: one subtraction per brick); iso, the
// bricks reaching the iso value; the attenuation sum, the bricks with mu > 0 somewhere. Other
// modes skip by the ray's state (in raycast.comp) and mark every brick. Sets each brick's
// distance to 0 (visible) or the cap; brick_distance.comp then spreads the distances.
#extension GL_GOOGLE_include_directive : require
#include "volume/empty_space.glsl"

layout(local_size_x = 64) in;
layout(binding = 0, std430) buffer Bricks { Brick bricks[]; };
layout(binding = 1, std430) readonly buffer Prefix { uint prefix[]; };
layout(push_constant) uniform Push {
  vec4 tfMap;     // x, y: tf coordinate u = (physical - x) * y; z: table entries; w: total bricks
  vec4 criterion; // x: kind (0 all, 1 transfer function, 2 iso, 3 attenuation); y, z: iso value,
                  // or mu = y v + z; w: distance cap
} p;

void main() {
  const int i = int(gl_GlobalInvocationID.x);
  if (i >= int(p.tfMap.w)) return;
  const int kind = int(p.criterion.x);
  const float lo = bricks[i].minValue, hi = bricks[i].maxValue;
  bool visible = true;
  if (kind == 1) {
    const int n = int(p.tfMap.z);
    const float uLow = clamp((lo - p.tfMap.x) * p.tfMap.y, 0.0, 1.0);
    const float uHigh = clamp((hi - p.tfMap.x) * p.tfMap.y, 0.0, 1.0);
    // One entry more on each side than the exact range needs: float rounding of the coordinate
    // may then only mark a brick visible, never hide one.
    const int a = clamp(int(floor(uLow * float(n - 1))) - 1, 0, n - 1);
    const int b = clamp(int(ceil(uHigh * float(n - 1))) + 1, 0, n - 1);
    visible = prefix[b] - (a > 0 ? prefix[a - 1] : 0u) > 0u;
  } else if (kind == 2) {
    visible = hi >= p.criterion.y;
  } else if (kind == 3) {
    visible = max(p.criterion.y * lo, p.criterion.y * hi) + p.criterion.z > 0.0;
  }
  bricks[i].visible = visible ? 1.0 : 0.0;
  bricks[i].distance = visible ? 0.0 : p.criterion.w;
}

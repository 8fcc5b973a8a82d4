#version 460
// Fluoroscopy processing for the vessel region, two passes selected by kPass:
//   0: recursive temporal filter  state = a * raw + (1 - a) * state   (a = 1 resets)
//   1: unsharp mask  processed = state + k * (state - blur(state)), blur = 3x3 binomial,
//      clamp-to-edge, as core/fluoro_reference.cpp computes in double.
#extension GL_GOOGLE_include_directive : require
#include "shared/fluoro.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const int kPass = 0;
layout(binding = 0, std430) readonly buffer Raw { float raw[]; };
layout(binding = 1, std430) buffer State { float state[]; };
layout(binding = 2, std430) writeonly buffer Processed { float processed[]; };
layout(push_constant) uniform Push { FluoroPush p; };
void main() {
  const ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  if (pix.x >= p.size.x || pix.y >= p.size.y) return;
  const int i = pix.y * p.size.x + pix.x;
  if (kPass == 0) {
    // A reset overwrites the history outright: 0 * (uninitialised memory) could be NaN.
    state[i] = p.temporalWeight >= 1.0 ? raw[i] : p.temporalWeight * raw[i] + (1.0 - p.temporalWeight) * state[i];
    return;
  }
  float blur = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const ivec2 q = clamp(pix + ivec2(dx, dy), ivec2(0), p.size - 1);
      const float w = float((2 - abs(dx)) * (2 - abs(dy))) / 16.0;
      blur += w * state[q.y * p.size.x + q.x];
    }
  processed[i] = clamp(state[i] + p.sharpenAmount * (state[i] - blur), 0.0, 1.0);
}

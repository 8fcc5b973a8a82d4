#version 460
// Fluoroscopy processing for the vessel region in one pass (core/fluoro_reference.cpp mirrors
// it in double):
//   state'    = a * raw + (1 - a) * state        recursive temporal filter (a = 1 resets)
//   processed = clamp(state' + k * (state' - binomial3x3(state')), 0, 1)   unsharp mask
// The 3x3 neighbourhood's new states are recomputed here from raw and the old state, so one
// dispatch does both steps; the state ping-pongs between two buffers (read one, write the
// other) so no invocation reads a neighbour's already-updated value.
#extension GL_GOOGLE_include_directive : require
#include "shared/fluoro.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0, std430) readonly buffer Raw { float raw[]; };
layout(binding = 1, std430) readonly buffer StateIn { float stateIn[]; };
layout(binding = 2, std430) writeonly buffer StateOut { float stateOut[]; };
layout(binding = 3, std430) writeonly buffer Processed { float processed[]; };
layout(push_constant) uniform Push { FluoroPush p; };

float filtered(ivec2 q) {
  q = clamp(q, ivec2(0), p.size - 1);
  const int i = q.y * p.size.x + q.x;
  // A reset overwrites the history outright: 0 * (uninitialised memory) could be NaN.
  return p.temporalWeight >= 1.0 ? raw[i] : p.temporalWeight * raw[i] + (1.0 - p.temporalWeight) * stateIn[i];
}

// The workgroup's 8x8 pixels plus a one-pixel apron of new states, computed once each.
shared float tile[10][10];

void main() {
  const ivec2 origin = ivec2(gl_WorkGroupID.xy) * 8 - 1;
  for (uint t = gl_LocalInvocationIndex; t < 100u; t += 64u)
    tile[t / 10u][t % 10u] = filtered(origin + ivec2(int(t % 10u), int(t / 10u)));
  barrier();
  const ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  if (pix.x >= p.size.x || pix.y >= p.size.y) return;
  const ivec2 l = ivec2(gl_LocalInvocationID.xy) + 1;
  float blur = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      // Clamp-to-edge at the image border: the apron already holds the clamped pixels' values.
      blur += float((2 - abs(dx)) * (2 - abs(dy))) / 16.0 * tile[l.y + dy][l.x + dx];
    }
  const float s = tile[l.y][l.x];
  const int i = pix.y * p.size.x + pix.x;
  stateOut[i] = s;
  processed[i] = clamp(s + p.sharpenAmount * (s - blur), 0.0, 1.0);
}

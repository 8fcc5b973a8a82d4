#version 460
// Builds the pre-integrated classification table on the GPU when the transfer function or the
// step changes (render/preintegration.h holds the same computation in double): entry (f, b) is
// the emission-absorption integral of a segment of length D whose tf coordinate runs linearly
// from f / (n-1) to b / (n-1), by the midpoint rule over `steps` sub-steps of the 1-D table.
#extension GL_GOOGLE_include_directive : require
#include "volume/classify.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D tfTable;
layout(binding = 1, rgba32f) uniform writeonly image2D segments;
layout(push_constant) uniform Push {
  int size;         // entries per axis of the output
  int steps;
  float segmentMm;  // D
  float pad;
} p;

void main() {
  const ivec2 fb = ivec2(gl_GlobalInvocationID.xy);
  if (fb.x >= p.size || fb.y >= p.size) return;
  const float front = float(fb.x) / float(p.size - 1), back = float(fb.y) / float(p.size - 1);
  const float dt = p.segmentMm / float(p.steps);
  vec3 color = vec3(0.0);
  float alpha = 0.0;
  for (int k = 0; k < p.steps; ++k) {
    const vec4 e = tableLookup(tfTable, front + (back - front) * (float(k) + 0.5) / float(p.steps));
    const float a = oneMinusExpNeg(e.a * dt);
    const float w = (1.0 - alpha) * a;
    color += w * e.rgb;
    alpha += w;
  }
  imageStore(segments, fb, vec4(color, alpha));
}

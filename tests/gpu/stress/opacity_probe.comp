#version 460
// Evaluates oneMinusExpNeg(tau * ds) in float for pairs (tau, ds): the component every ray
// marcher and slice.frag include (shaders/volume/classify.glsl), so no copy can drift.
#extension GL_GOOGLE_include_directive : require
#include "volume/classify.glsl"
layout(local_size_x = 64) in;
layout(binding = 0, std430) readonly buffer Inputs { vec2 tauDs[]; };
layout(binding = 1, std430) writeonly buffer Outputs { float alpha[]; };
layout(push_constant) uniform Push { uint count; };

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  alpha[i] = oneMinusExpNeg(tauDs[i].x * tauDs[i].y);
}

#version 460
// Evaluates slice.frag's oneMinusExpNeg(tau * ds) in float for pairs (tau, ds). The function
// below must stay a byte-for-byte copy of the one in shaders/render/slice.frag: the test
// compares the two texts and fails when they differ.
layout(local_size_x = 64) in;
layout(binding = 0, std430) readonly buffer Inputs { vec2 tauDs[]; };
layout(binding = 1, std430) writeonly buffer Outputs { float alpha[]; };
layout(push_constant) uniform Push { uint count; };

float oneMinusExpNeg(float x) {
  // 1 - exp(-x) without cancellation for the tiny optical depths of thin, faint samples.
  return x < 1e-3 ? x * (1.0 - x * (0.5 - x / 6.0)) : 1.0 - exp(-x);
}

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  alpha[i] = oneMinusExpNeg(tauDs[i].x * tauDs[i].y);
}

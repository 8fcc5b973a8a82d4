#version 460
// Classifies one slab sample and composites it with the over operator (fixed-function
// blending, back to front). The transfer function holds colour and an extinction coefficient
// tau (1/mm); the sample's opacity is 1 - exp(-tau * ds) with ds the length of this ray between
// two slice planes (spacing / cos of the ray's angle to the central ray), so opacity is correct
// for any slice spacing and across the cone. Fully transparent samples are discarded so the
// stencil keeps its earlier label there. core/slab_reference.cpp mirrors this in double.
#extension GL_GOOGLE_include_directive : require
#include "shared/fusion.h"
layout(location = 0) in vec3 textureCoord;
layout(location = 1) in vec3 worldPosition;
layout(binding = 0, std140) uniform Frame { FusionUniforms u; };
layout(binding = 1) uniform sampler3D softTissue;
layout(binding = 2) uniform sampler2D transferFunction;  // 1 row: rgb, tau
layout(location = 0) out vec4 color;

float oneMinusExpNeg(float x) {
  // 1 - exp(-x) without cancellation for the tiny optical depths of thin, faint samples.
  return x < 1e-3 ? x * (1.0 - x * (0.5 - x / 6.0)) : 1.0 - exp(-x);
}

void main() {
  const float value = textureLod(softTissue, textureCoord, 0.0).r;
  const float t = value * u.valueToTf.x + u.valueToTf.y;
  const vec4 tf = textureLod(transferFunction, vec2(t, 0.5), 0.0);
  const vec3 ray = worldPosition - u.sourceMm.xyz;
  const float ds = u.sliceParams.w * length(ray) / dot(ray, u.sliceParams.xyz);
  const float alpha = oneMinusExpNeg(tf.a * ds);
  if (alpha <= 0.0) discard;
  color = vec4(tf.rgb * alpha, alpha);
}

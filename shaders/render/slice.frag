#version 460
// Classifies one slab sample and composites it with the over operator (fixed-function
// blending, back to front). ds is the length of this ray between two slice planes (spacing /
// cos of the ray's angle to the central ray), so opacity is right for any slice spacing and
// across the cone. Fully transparent samples are discarded so the stencil keeps its earlier
// label there. core/slab_reference.cpp mirrors both variants in double.
//   kPreintegrated = 0: point classification; the table holds colour and an extinction
//     coefficient tau (1/mm) and alpha = 1 - exp(-tau ds).
//   kPreintegrated = 1: the segment from this slice (front) to the next farther one (back) is
//     classified as a whole from the pre-integrated table (render/preintegration.h), indexed by
//     the front and back samples, its alpha corrected from the table's length D to ds.
#extension GL_GOOGLE_include_directive : require
#include "shared/fusion.h"
#include "volume/classify.glsl"
layout(constant_id = 0) const int kPreintegrated = 0;
layout(location = 0) in vec3 textureCoord;
layout(location = 1) in vec3 worldPosition;
layout(binding = 0, std140) uniform Frame { FusionUniforms u; };
layout(binding = 1) uniform sampler3D softTissue;
layout(binding = 2) uniform sampler2D transferFunction;  // point: 256 x 1 (rgb, tau); pre-integrated: 256 x 256
// Samples map to tf coordinates u = (value - tf min) / (tf max - tf min) (valueToTf.xy), the
// convention of shaders/volume/classify.glsl.
layout(location = 0) out vec4 color;

void main() {
  const vec3 ray = worldPosition - u.sourceMm.xyz;
  const float rayLength = length(ray);
  const float ds = u.sliceParams.w * rayLength / dot(ray, u.sliceParams.xyz);
  const float front = textureLod(softTissue, textureCoord, 0.0).r * u.valueToTf.x + u.valueToTf.y;
  if (kPreintegrated == 0) {
    const vec4 tf = tableLookup(transferFunction, front);
    const float alpha = oneMinusExpNeg(tf.a * ds);
    if (alpha <= 0.0) discard;
    color = vec4(tf.rgb * alpha, alpha);
  } else {
    const vec3 backWorld = worldPosition + ray * (ds / rayLength);
    const vec3 backCoord = (u.textureFromWorld * vec4(backWorld, 1.0)).xyz;
    const float back = textureLod(softTissue, backCoord, 0.0).r * u.valueToTf.x + u.valueToTf.y;
    // alpha' = 1 - (1 - alpha)^(ds / D); the colour follows the opacity.
    const vec4 segment = preintegratedSegment(transferFunction, front, back, ds, u.valueToTf.z);
    if (segment.a <= 0.0) discard;
    color = segment;
  }
}

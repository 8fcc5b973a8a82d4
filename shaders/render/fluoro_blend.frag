#version 460
// Subpass 3: the fluoroscopy frame blended per stencil region. The pipeline's stencil test
// (reference = region) routes each pixel to exactly one of three draws; kRegion selects the
// weights. Detector pixels map 1:1 to framebuffer pixels, so frames are fetched, not filtered.
#extension GL_GOOGLE_include_directive : require
#include "shared/fusion.h"
layout(constant_id = 0) const int kRegion = 0;
layout(binding = 0, std140) uniform Frame { FusionUniforms u; };
layout(input_attachment_index = 0, binding = 1) uniform subpassInput layer;
layout(binding = 2, std430) readonly buffer Raw { float raw[]; };
layout(binding = 3, std430) readonly buffer Processed { float processed[]; };
layout(location = 0) out vec4 color;
void main() {
  const ivec2 pix = ivec2(gl_FragCoord.xy);
  const int index = pix.y * int(u.framebuffer.x) + pix.x;
  const float fluoro = u.useProcessed[kRegion] > 0.5 ? processed[index] : raw[index];
  const vec3 layerColor = subpassLoad(layer).rgb;
  const vec3 rgb = u.layerWeight[kRegion] * layerColor + u.fluoroWeight[kRegion] * fluoro * u.fluoroTint.rgb;
  color = vec4(clamp(rgb, 0.0, 1.0), 1.0);
}

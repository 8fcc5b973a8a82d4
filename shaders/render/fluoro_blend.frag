#version 460
// Subpass 3: the fluoroscopy frame, processed and blended per stencil region, in one full-screen
// draw. The stencil labels of subpasses 1-2 arrive as an input attachment, so every pixel runs
// this shader exactly once; that also makes it the place for the per-pixel recursive filter.
//
// Processing (core/fluoro_reference.h in double): temporal filter T = a raw + (1 - a) T, then
// unsharp mask U = T + k (T - binomial3x3(T)), clamp-to-edge, processed = clamp(U, 0, 1).
// Both steps are linear and shift-invariant, so the history is kept after sharpening:
// U = a unsharp(raw) + (1 - a) U. The 3x3 neighbourhood then comes from the raw frame, which
// nothing writes during the draw, and each pixel reads and writes only its own history.
#extension GL_GOOGLE_include_directive : require
#include "shared/fusion.h"
layout(binding = 0, std140) uniform Frame { FusionUniforms u; };
layout(input_attachment_index = 0, binding = 1) uniform subpassInput layer;
layout(input_attachment_index = 1, binding = 2) uniform usubpassInput regionLabels;  // stencil aspect
layout(binding = 3, std430) readonly buffer Raw { float raw[]; };
layout(binding = 4, std430) buffer History { float history[]; };  // unclamped U of the last frame
layout(location = 0) out vec4 color;

float unsharpRaw(ivec2 pix, ivec2 size, float centre) {
  const int x0 = max(pix.x - 1, 0), x1 = min(pix.x + 1, size.x - 1);
  const int r0 = max(pix.y - 1, 0) * size.x, r1 = pix.y * size.x, r2 = min(pix.y + 1, size.y - 1) * size.x;
  const float top = raw[r0 + x0] + 2.0 * raw[r0 + pix.x] + raw[r0 + x1];
  const float mid = raw[r1 + x0] + 2.0 * centre + raw[r1 + x1];
  const float bottom = raw[r2 + x0] + 2.0 * raw[r2 + pix.x] + raw[r2 + x1];
  const float blur = (top + 2.0 * mid + bottom) * (1.0 / 16.0);
  return centre + u.fluoroFilter.y * (centre - blur);
}

void main() {
  const ivec2 pix = ivec2(gl_FragCoord.xy);
  const ivec2 size = ivec2(u.framebuffer.xy);
  const int index = pix.y * size.x + pix.x;
  const float rawValue = raw[index];
  float sharpened;
  if (u.fluoroFilter.z > 0.5) {  // a new frame advances the filter
    const float a = u.fluoroFilter.x;
    const float s = unsharpRaw(pix, size, rawValue);
    // A reset overwrites the history outright: 0 * (uninitialised memory) could be NaN.
    sharpened = a >= 1.0 ? s : a * s + (1.0 - a) * history[index];
    history[index] = sharpened;
  } else {
    sharpened = history[index];
  }
  const uint region = min(subpassLoad(regionLabels).r, 2u);
  const float fluoro = u.useProcessed[region] > 0.5 ? clamp(sharpened, 0.0, 1.0) : rawValue;
  const vec3 layerColor = subpassLoad(layer).rgb;
  const vec3 rgb = u.layerWeight[region] * layerColor + u.fluoroWeight[region] * fluoro * u.fluoroTint.rgb;
  color = vec4(clamp(rgb, 0.0, 1.0), 1.0);
}

#version 460
// Zoom rendering's enlargement (seed 002, after Mazuryk et al.): a reduced-resolution render
// target enlarged to the full one by bicubic convolution (Keys, a = -1/2: Catmull-Rom) with
// clamp-to-edge addressing, then clamped to the range of the 2 x 2 nearest source pixels, so
// edges do not ring (render/volume/target_ops.h; the CPU reference in
// render/reference/reference_upscale.h computes the same in double). The two grids cover the
// same view (geometry/camera.h resampleRayGrid): destination pixel x sits at source position
// (x + 1/2) sw / dw - 1/2.
#extension GL_GOOGLE_include_directive : require
#include "shared/volume_render.h"
layout(local_size_x = AF_IMAGE_GROUP_SIZE, local_size_y = AF_IMAGE_GROUP_SIZE) in;
layout(binding = 0, rgba32f) uniform readonly image2D source;
layout(binding = 1, rgba32f) uniform writeonly image2D destination;
layout(push_constant) uniform Push { ivec4 sizes; };  // source w, h; destination w, h

float keys(float x) {
  x = abs(x);
  if (x < 1.0) return (1.5 * x - 2.5) * x * x + 1.0;
  if (x < 2.0) return ((-0.5 * x + 2.5) * x - 4.0) * x + 2.0;
  return 0.0;
}

vec4 texel(int x, int y) { return imageLoad(source, clamp(ivec2(x, y), ivec2(0), sizes.xy - 1)); }

void main() {
  const ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  if (pix.x >= sizes.z || pix.y >= sizes.w) return;
  const vec2 p = (vec2(pix) + 0.5) * vec2(sizes.xy) / vec2(sizes.zw) - 0.5;
  const ivec2 base = ivec2(floor(p));
  const vec2 f = p - vec2(base);
  vec4 sum = vec4(0.0);
  for (int j = -1; j <= 2; ++j) {
    const float wy = keys(float(j) - f.y);
    vec4 row = vec4(0.0);
    for (int i = -1; i <= 2; ++i) row += keys(float(i) - f.x) * texel(base.x + i, base.y + j);
    sum += wy * row;
  }
  const vec4 a = texel(base.x, base.y), b = texel(base.x + 1, base.y), c = texel(base.x, base.y + 1),
             d = texel(base.x + 1, base.y + 1);
  sum = clamp(sum, min(min(a, b), min(c, d)), max(max(a, b), max(c, d)));
  imageStore(destination, pix, sum);
}

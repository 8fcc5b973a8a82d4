#version 460
// X-ray line integrals (DRR) through a volume from a point source to each detector pixel.
// Midpoint rule over N = ceil(L / step) equal sub-intervals of the in-grid segment, as
// core/perspective_projection.cpp does in double. mu = max(0, value * muScale + muOffset)
// with value the physical sample (valueScale/valueOffset folded into muScale/muOffset).
#extension GL_GOOGLE_include_directive : require
#include "shared/drr.h"
#include "volume/ray.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1, std430) writeonly buffer Output { float pixels[]; };
layout(push_constant) uniform Push { DrrPush p; };

void main() {
  const ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  if (pix.x >= p.size.x || pix.y >= p.size.y) return;
  const vec3 dims = vec3(textureSize(volumeTex, 0));
  const vec3 s = p.sourceVoxel.xyz;
  const vec3 ray = p.pixelVoxel.xyz + float(pix.x) * p.duVoxel.xyz + float(pix.y) * p.dvVoxel.xyz - s;
  const float rayLengthMm = length(p.rayMm.xyz + float(pix.x) * p.duMm.xyz + float(pix.y) * p.dvMm.xyz);

  // The segment from the source (t = 0) to the pixel (t = 1) inside the grid's outer faces.
  float t0 = 0.0, t1 = 1.0;
  clipToGrid(s, ray, dims, t0, t1);
  float sum = 0.0;
  const float lengthMm = (t1 - t0) * rayLengthMm;
  if (lengthMm > 0.0) {
    const int n = max(1, int(ceil(lengthMm / p.sourceVoxel.w)));
    const float dt = (t1 - t0) / float(n);
    // Texture coordinate of the first midpoint and the step between midpoints.
    // (computed per sample, not accumulated, so float error does not grow along the ray).
    const vec3 tc0 = (s + (t0 + 0.5 * dt) * ray + 0.5) / dims;
    const vec3 dtc = dt * ray / dims;
    const float muScale = p.pixelVoxel.w, muOffset = p.duVoxel.w;
    for (int k = 0; k < n; ++k)
      sum += max(0.0, textureLod(volumeTex, tc0 + float(k) * dtc, 0.0).r * muScale + muOffset);
    sum *= lengthMm / float(n);
  }
  pixels[pix.y * p.size.x + pix.x] = sum;
}

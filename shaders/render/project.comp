#version 460
// Parallel-projection ray caster: maximum (MIP), minimum (MinIP) or mean along each ray.
// Sample positions are origin + x du + y dv + k step for every integer k whose position lies in
// [0,1]^3, exactly as core/parallel_projection.cpp's reference computes them in double.
#extension GL_GOOGLE_include_directive : require
#include "shared/projection.h"
#include "volume/ray.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const int kMode = 0;  // 0 maximum, 1 minimum, 2 mean

layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1, std430) writeonly buffer Output { float pixels[]; };
layout(push_constant) uniform Push { ProjectionPush p; };

void main() {
  const ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  if (pix.x >= p.size.x || pix.y >= p.size.y) return;
  const vec3 o = p.origin.xyz + float(pix.x) * p.du.xyz + float(pix.y) * p.dv.xyz;
  const vec3 s = p.step.xyz;

  // The unit texture box in units of samples: the lattice k = ceil(tEnter) .. floor(tExit).
  float tEnter = 0.0, tExit = 1e30;
  clipToBox(o, s, vec3(0.0), vec3(1.0), tEnter, tExit);
  int kFirst = 0, kLast = -1;
  if (tEnter <= tExit) latticeRange(tEnter, tExit, 1.0, kFirst, kLast);
  float result = p.missValue;
  if (kFirst <= kLast) {
    float acc = kMode == 0 ? -3.4e38 : (kMode == 1 ? 3.4e38 : 0.0);
    for (int k = kFirst; k <= kLast; ++k) {
      const float v = textureLod(volumeTex, o + float(k) * s, 0.0).r;
      if (kMode == 0) acc = max(acc, v);
      else if (kMode == 1) acc = min(acc, v);
      else acc += v;
    }
    if (kMode == 2) acc /= float(kLast - kFirst + 1);
    result = acc * p.valueScale + p.valueOffset;
  }
  pixels[pix.y * p.size.x + pix.x] = result;
}

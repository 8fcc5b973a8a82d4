#version 460
// Pre-classification: the transfer function applied to every voxel, stored as (tau rgb, tau)
// so that interpolating the classified field interpolates extinction-weighted colour (no
// colour bleeding from transparent neighbours). Run when the volume or the function changes.
#extension GL_GOOGLE_include_directive : require
#include "volume/classify.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1) uniform sampler2D tfTable;
layout(binding = 2, rgba16f) uniform writeonly image3D classified;
layout(push_constant) uniform Push {
  vec4 valueMap;  // x, y: physical = texel * x + y; z, w: u = (physical - z) * w
} p;

void main() {
  const ivec3 v = ivec3(gl_GlobalInvocationID);
  if (any(greaterThanEqual(v, textureSize(volumeTex, 0)))) return;
  const float value = texelFetch(volumeTex, v, 0).r * p.valueMap.x + p.valueMap.y;
  const vec4 e = tableLookup(tfTable, (value - p.valueMap.z) * p.valueMap.w);
  imageStore(classified, v, vec4(e.rgb * e.a, e.a));
}

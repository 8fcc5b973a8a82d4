#version 460
// DVR by view-aligned texture slicing (seed 001's texture mapping), back to front with the
// fixed-function over operator: each fragment is the sample of its slice, classified and
// shaded by the same components as the ray caster (render/volume/render_settings.h). The
// slices are planes at depths k h from the view point, so an orthographic view samples the
// same points as the ray caster; a perspective view samples planes where the ray caster
// samples spheres. ds is the ray's length between two planes (h / cos of the ray's angle to the
// view direction), so opacity is right across the field of view. With adaptive sampling the
// planes sit at the adaptive lattice's depths (volume/ray.glsl) and h is the slice's own
// thickness, the distance to the next plane.
#extension GL_GOOGLE_include_directive : require
#include "shared/volume_slicing.h"
#include "volume/ray.glsl"
#include "volume/sample.glsl"
#include "volume/classify.glsl"
#include "volume/shade.glsl"

layout(constant_id = 0) const int kClassification = kClassPost;
layout(constant_id = 1) const int kInterpolation = kInterpLinear;
layout(constant_id = 2) const int kShading = 0;
layout(location = 0) in vec3 worldPosition;
layout(binding = 0, std140) uniform Frame { VolumeSliceUniforms u; };
layout(binding = 1) uniform sampler3D volumeTex;
layout(binding = 2) uniform sampler2D tfTable;      // AF_TF_TABLE_SIZE x 1: rgb, tau
layout(binding = 3) uniform sampler2D segmentTable; // pre-integrated segments (or the tf table)
layout(location = 0) out vec4 color;

float fieldAt(vec3 world, vec3 invDims) {
  const vec3 voxel = (u.voxelFromWorld * vec4(world, 1.0)).xyz;
  return sampleVolume(volumeTex, voxel, invDims, kInterpolation) * u.valueMap.x + u.valueMap.y;
}

vec3 shadeFragment(vec3 rgb, vec3 world, vec3 dir, float t, vec3 invDims) {
  if (kShading == 1) {
    const vec3 voxel = (u.voxelFromWorld * vec4(world, 1.0)).xyz;
    const vec3 g = gradientCentral(volumeTex, voxel, invDims, kInterpolation) * u.valueMap.x;
    rgb = blinnPhong(rgb, mat3(u.worldGradientFromVoxelGradient) * g, dir, u.shading, u.shading2.x);
  }
  if (u.shading2.y > 0.0) rgb = depthShade(rgb, t, u.shading2.y, u.shading2.z, u.shading2.w);
  return rgb;
}

void main() {
  const vec3 invDims = 1.0 / u.dims.xyz;
  const vec3 ray = worldPosition - u.eye.xyz;
  const bool ortho = u.eye.w > 0.5;
  const vec3 dir = ortho ? u.forward.xyz : normalize(ray);
  const float t = ortho ? dot(ray, u.forward.xyz) : length(ray);
  const float depth = dot(ray, u.forward.xyz);
  float h = u.forward.w;
  if (u.lattice.y > 0.0) {
    const Lattice lat = makeLattice(u.lattice);
    const int k = int(round(latticeIndex(depth, lat)));
    h = latticeThickness(k, latticePosition(k, lat), lat);
  }
  const float ds = ortho ? h : h * length(ray) / depth;
  const float front = (fieldAt(worldPosition, invDims) - u.valueMap.z) * u.valueMap.w;
  if (kClassification == kClassPost) {
    const vec4 e = tableLookup(tfTable, front);
    const float alpha = oneMinusExpNeg(e.a * ds);
    if (alpha <= 0.0) discard;
    color = vec4(shadeFragment(e.rgb, worldPosition, dir, t, invDims) * alpha, alpha);
  } else {
    // The segment from this slice to the next farther one, shaded at its back end as the ray
    // caster shades it.
    const vec3 backWorld = worldPosition + dir * ds;
    const float back = (fieldAt(backWorld, invDims) - u.valueMap.z) * u.valueMap.w;
    const vec4 s = preintegratedSegment(segmentTable, front, back, ds, u.dims.w);
    if (s.a <= 0.0) discard;
    color = vec4(shadeFragment(s.rgb / s.a, backWorld, dir, t + ds, invDims) * s.a, s.a);
  }
}

#version 460
// The volume ray caster: one invocation per target pixel marches its camera ray front to back
// through the lattice t_k = k h and composites by the mode (render/volume/render_settings.h
// defines every quantity; render/reference/ holds the same computation in double). Variants are
// specialization constants; the work is in the components of shaders/volume/*.glsl.
#extension GL_GOOGLE_include_directive : require
#include "shared/volume_render.h"
#include "volume/ray.glsl"
#include "volume/sample.glsl"
#include "volume/classify.glsl"
#include "volume/composite.glsl"
#include "volume/shade.glsl"
#include "volume/empty_space.glsl"

layout(local_size_x = AF_IMAGE_GROUP_SIZE, local_size_y = AF_IMAGE_GROUP_SIZE) in;
layout(constant_id = 0) const int kMode = kModeDvr;
layout(constant_id = 1) const int kClassification = kClassPost;
layout(constant_id = 2) const int kInterpolation = kInterpLinear;
layout(constant_id = 3) const int kShading = 0;           // Blinn-Phong on gradients (Dvr; Iso always)
layout(constant_id = 4) const int kSobel = 0;             // gradient operator: 0 central differences
layout(constant_id = 5) const int kSkipping = 1;          // empty-space and result-bound skipping
layout(constant_id = 6) const int kGradientOpacity = 0;   // 2-D transfer function (value x |gradient|)

layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1) uniform sampler2D tfTable;        // AF_TF_TABLE_SIZE x 1: rgb, tau
layout(binding = 2) uniform sampler2D auxTable;       // pre-integrated segments, or |gradient| factors
layout(binding = 3) uniform sampler3D classifiedTex;  // pre-classification: (tau rgb, tau)
layout(binding = 4, std430) readonly buffer Bricks { Brick bricks[]; };
layout(binding = 5, rgba32f) uniform writeonly image2D target;
layout(binding = 6, std430) writeonly buffer Stats { uvec2 groupSamples[]; };  // (taken, skipped) per workgroup
layout(binding = 7, std140) uniform Frame { VolumeRenderUniforms u; };

shared uint groupTaken;
shared uint groupSkipped;

float physical(float texel) { return texel * u.valueMap.x + u.valueMap.y; }
float tfCoord(float value) { return (value - u.valueMap.z) * u.valueMap.w; }
float fieldAt(vec3 voxel, vec3 invDims) { return physical(sampleVolume(volumeTex, voxel, invDims, kInterpolation)); }

vec3 worldGradient(vec3 voxel, vec3 invDims) {
  const vec3 g = kSobel == 1 ? gradientSobel(volumeTex, voxel, invDims, kInterpolation)
                             : gradientCentral(volumeTex, voxel, invDims, kInterpolation);
  return mat3(u.worldGradientFromVoxelGradient) * (g * u.valueMap.x);
}

vec3 shadeSample(vec3 rgb, vec3 voxel, vec3 invDims, vec3 dir, float t, bool lit) {
  if (lit) rgb = blinnPhong(rgb, worldGradient(voxel, invDims), dir, u.shading, u.shading2.x);
  if (u.shading2.y > 0.0) rgb = depthShade(rgb, t, u.shading2.y, u.shading2.z, u.shading2.w);
  return rgb;
}

// Whether brick br can change the result given the state so far (exact: see empty_space.glsl).
bool brickIsSkippable(Brick br, float current, bool cvpPending) {
  if (kMode == kModeDvr) return br.visible < 0.5;
  if (kMode == kModeMip) return br.maxValue <= current;
  if (kMode == kModeMinIp) return br.minValue >= current;
  if (kMode == kModeIso) return br.maxValue < u.xray.w;
  if (kMode == kModeCvp) return br.maxValue < u.window.w && br.maxValue <= current && !cvpPending;
  if (kMode == kModeXraySum) return br.minValue == br.maxValue || max(u.xray.x * br.minValue, u.xray.x * br.maxValue) + u.xray.y <= 0.0;
  return br.minValue == br.maxValue;  // XrayAverage: a constant brick adds its value per sample
}

void main() {
  if (gl_LocalInvocationIndex == 0) {
    groupTaken = 0u;
    groupSkipped = 0u;
  }
  barrier();
  const ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  uint taken = 0u, skipped = 0u;
  if (pix.x < u.counts.y && pix.y < u.counts.z) {
    const vec3 origin = u.origin00.xyz + float(pix.x) * u.originDi.xyz + float(pix.y) * u.originDj.xyz;
    const vec3 dir = normalize(u.direction00.xyz + float(pix.x) * u.directionDi.xyz + float(pix.y) * u.directionDj.xyz);
    const vec3 voxelOrigin = (u.voxelFromWorld * vec4(origin, 1.0)).xyz;
    const vec3 voxelDir = mat3(u.voxelFromWorld) * dir;  // voxels per mm along the ray
    const vec3 dims = u.dims.xyz, invDims = 1.0 / dims;
    const float h = u.dims.w;

    float t0 = u.origin00.w, t1 = 3.4e38;
    clipToGrid(voxelOrigin, voxelDir, dims, t0, t1);
    for (int i = 0; i < u.counts.x; ++i) clipToHalfSpace(origin, dir, u.clipPlanes[i], t0, t1);
    int kFirst = 0, kLast = -1;
    if (t0 <= t1) latticeRange(t0, t1, h, kFirst, kLast);

    OverAccumulator acc = overBegin();
    CvpState cvp = cvpBegin();
    float scalar = kMode == kModeMip ? -3.4e38 : (kMode == kModeMinIp ? 3.4e38 : 0.0);
    float previous = -3.4e38, front = 0.0;
    bool haveFront = false, frontInvisible = false, hit = false;
    vec3 hitRgb = vec3(0.0);
    // Positions relative to the first sample, so float error does not grow with the distance
    // of the ray's origin (an orthographic camera starts far behind the volume).
    const float tFirst = float(kFirst) * h;
    const vec3 voxelFirst = voxelOrigin + tFirst * voxelDir;
    int k = kFirst;
    while (k <= kLast) {
      // From the index relative to the first sample: float(k) * h - tFirst would round at the
      // distance of the ray's origin (1e4 mm back for an orthographic camera).
      const float dt = float(k - kFirst) * h;
      const float t = tFirst + dt;
      const vec3 voxel = voxelFirst + dt * voxelDir;
      bool sampleInvisible = false;  // this sample lies in a brick the classification hides
      if (kSkipping == 1) {
        const ivec3 b = brickOf(voxel, u.bricks.xyz);
        const Brick br = bricks[brickIndex(b, u.bricks.xyz)];
        if (brickIsSkippable(br, kMode == kModeCvp ? cvp.best : scalar, cvp.candidate > -3.0e38)) {
          // First lattice sample at or beyond the brick's exit; at least one step of progress.
          const float exitFromFirst = brickExit(voxelFirst, voxelDir, b);
          const int kNext = min(max(kFirst + int(ceil(exitFromFirst / h)), k + 1), kLast + 1);
          if (kClassification == kClassPreintegrated && kMode == kModeDvr) {
            // A segment may be dropped only when both its ends lie in hidden bricks: the ray
            // runs through adjacent bricks whose ranges (margins included) overlap, so the
            // values between the ends stay in their union, where the function is zero. The
            // segment into this brick from a visible one is composited; the brick's last
            // sample is kept as the front of the segment into the next brick.
            sampleInvisible = true;
            if ((!haveFront || frontInvisible) && kNext - 1 > k) {
              skipped += uint(kNext - 1 - k);
              k = kNext - 1;
              haveFront = false;
              continue;
            }
          } else {
            if (kMode == kModeXrayAverage || kMode == kModeXraySum) {
              const float n = float(kNext - k);
              scalar += kMode == kModeXrayAverage ? n * br.minValue : n * max(0.0, u.xray.x * br.minValue + u.xray.y) * h;
            }
            skipped += uint(kNext - k);
            k = kNext;
            previous = -3.4e38;  // the sample before the next one was not taken
            continue;
          }
        }
      }
      taken += 1u;
      if (kMode == kModeDvr && kClassification == kClassPre) {
        const vec4 c = kInterpolation == kInterpNearest
                           ? texelFetch(classifiedTex, clamp(ivec3(floor(voxel + 0.5)), ivec3(0), ivec3(dims) - 1), 0)
                           : textureLod(classifiedTex, (voxel + 0.5) * invDims, 0.0);
        const float alpha = oneMinusExpNeg(c.a * h);
        if (alpha > 0.0) overAdd(acc, shadeSample(c.rgb / c.a, voxel, invDims, dir, t, kShading == 1), alpha, c.a * h);
      } else {
        const float value = fieldAt(voxel, invDims);
        if (kMode == kModeDvr && kClassification == kClassPost) {
          vec4 e = tableLookup(tfTable, tfCoord(value));
          if (kGradientOpacity == 1 && e.a > 0.0)
            e.a *= tableLookup(auxTable, length(worldGradient(voxel, invDims)) * u.gradientTf.x).r;
          const float alpha = oneMinusExpNeg(e.a * h);
          if (alpha > 0.0) overAdd(acc, shadeSample(e.rgb, voxel, invDims, dir, t, kShading == 1), alpha, e.a * h);
        } else if (kMode == kModeDvr) {  // pre-integrated: segment from the previous sample to this one
          const float back = tfCoord(value);
          if (haveFront) {
            vec4 s = preintegratedSegment(auxTable, front, back, h, u.xray.z);
            if (s.a > 0.0) {
              const vec3 rgb = shadeSample(s.rgb / s.a, voxel, invDims, dir, t, kShading == 1);
              overAddPremultiplied(acc, vec4(rgb * s.a, s.a));
            }
          }
          front = back;
          haveFront = true;
          frontInvisible = sampleInvisible;
        } else if (kMode == kModeMip) {
          scalar = max(scalar, value);
        } else if (kMode == kModeMinIp) {
          scalar = min(scalar, value);
        } else if (kMode == kModeXrayAverage) {
          scalar += value;
        } else if (kMode == kModeXraySum) {
          scalar += max(0.0, u.xray.x * value + u.xray.y) * h;
        } else if (kMode == kModeCvp) {
          cvpAdd(cvp, value, u.window.w);
          if (cvp.found) break;
        } else if (kMode == kModeIso && value >= u.xray.w) {
          float hitFromFirst = dt;
          if (k > kFirst) {
            // Bisection of [t_k-1, t_k], then the secant through the bracket's ends. After a
            // skipped brick the previous sample was not taken: evaluate it.
            float lo = dt - h, hi = dt, vHi = value;  // relative to the first sample
            float vLo = previous > -3.0e38 ? previous : fieldAt(voxelFirst + lo * voxelDir, invDims);
            for (int i = 0; i < int(u.surface.w); ++i) {
              const float mid = 0.5 * (lo + hi);
              const float vm = fieldAt(voxelFirst + mid * voxelDir, invDims);
              if (vm >= u.xray.w) { hi = mid; vHi = vm; } else { lo = mid; vLo = vm; }
            }
            hitFromFirst = vHi > vLo ? lo + (hi - lo) * clamp((u.xray.w - vLo) / (vHi - vLo), 0.0, 1.0) : hi;
          }
          const vec3 hitVoxel = voxelFirst + hitFromFirst * voxelDir;
          hitRgb = shadeSample(u.surface.rgb, hitVoxel, invDims, dir, tFirst + hitFromFirst, true);
          hit = true;
          break;
        }
        previous = value;
      }
      if (kMode == kModeDvr && acc.transmittance < u.background.w) break;
      ++k;
    }

    vec4 outColor;
    if (kMode == kModeDvr) {
      const float opacity = overOpacity(acc);
      outColor = vec4(acc.color + (1.0 - opacity) * u.background.rgb, opacity);
    } else if (kMode == kModeIso) {
      outColor = hit ? vec4(hitRgb, 1.0) : vec4(u.background.rgb, 0.0);
    } else if (kFirst > kLast) {
      outColor = vec4(0.0, 0.0, 0.0, u.window.z);
    } else {
      float value = kMode == kModeCvp ? cvpEnd(cvp) : scalar;
      if (kMode == kModeXrayAverage) value /= float(kLast - kFirst + 1);
      float grey = windowGrey(value, u.window.xy);
      if (kMode == kModeXraySum) grey = 1.0 - grey;
      outColor = vec4(vec3(grey), value);
    }
    imageStore(target, pix, outColor);
  }
  atomicAdd(groupTaken, taken);
  atomicAdd(groupSkipped, skipped);
  barrier();
  if (gl_LocalInvocationIndex == 0)
    groupSamples[gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x] = uvec2(groupTaken, groupSkipped);
}

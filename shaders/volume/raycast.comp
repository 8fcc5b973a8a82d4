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
// 2-D transfer function (value x |gradient|, post-classification): bit 0 the gradient factor of
// the extinction, bit 1 the widgets (render/transfer_widgets.h).
layout(constant_id = 6) const int kGradientTf = 0;
layout(constant_id = 7) const int kAdaptive = 0;          // adaptive lattice (ray.glsl) instead of t_k = k h

layout(binding = 0) uniform sampler3D volumeTex;
layout(binding = 1) uniform sampler2D tfTable;        // AF_TF_TABLE_SIZE x 1: rgb, tau
layout(binding = 2) uniform sampler2D auxTable;       // pre-integrated segments, or |gradient| factors
layout(binding = 3) uniform sampler3D classifiedTex;  // pre-classification: (tau rgb, tau)
layout(binding = 4, std430) readonly buffer Bricks { Brick bricks[]; };
layout(binding = 5, rgba32f) uniform writeonly image2D target;
layout(binding = 6, std430) writeonly buffer Stats { uvec2 pixelSamples[]; };  // (taken, skipped) per pixel
layout(binding = 7, std140) uniform Frame { VolumeRenderUniforms u; };
layout(binding = 8) uniform sampler2D widgetTable;    // 2-D widgets: (tau rgb, tau) over value x |gradient|
// The iso search: per block of AF_BRICK_MARGIN^3 voxels, over it and its 26 neighbours, the
// largest value and the largest neighbour difference (surface_bound.comp).
layout(binding = 9, std430) readonly buffer SurfaceBound { vec2 surfaceBound[]; };

// Set where a loop ended before its work was done: llvmpipe ends every loop of an invocation
// (all loops together) after 65535 iterations (LP_MAX_TGSI_LOOP_ITERATIONS,
// vk::Context::shaderLoopLimit), so a ray of more passes than that would be composited short
// without a word. The pixel's stats carry AF_RAY_CUT_FLAG and the host refuses the frame
// (volume_renderer.cpp).
bool gLoopsCut = false;

float physical(float texel) { return texel * u.valueMap.x + u.valueMap.y; }
float tfCoord(float value) { return (value - u.valueMap.z) * u.valueMap.w; }
float fieldAt(vec3 voxel, vec3 invDims) { return physical(sampleVolume(volumeTex, voxel, invDims, kInterpolation)); }

vec3 worldGradient(vec3 voxel, vec3 invDims) {
  const vec3 g = kSobel == 1 ? gradientSobel(volumeTex, voxel, invDims, kInterpolation)
                             : gradientCentral(volumeTex, voxel, invDims, kInterpolation);
  return mat3(u.worldGradientFromVoxelGradient) * (g * u.valueMap.x);
}

vec3 shadeWithGradient(vec3 rgb, vec3 gradient, vec3 dir, float t, bool lit) {
  if (lit) rgb = blinnPhong(rgb, gradient, dir, u.shading, u.shading2.x);
  if (u.shading2.y > 0.0) rgb = depthShade(rgb, t, u.shading2.y, u.shading2.z, u.shading2.w);
  return rgb;
}
vec3 shadeSample(vec3 rgb, vec3 voxel, vec3 invDims, vec3 dir, float t, bool lit) {
  return shadeWithGradient(rgb, lit ? worldGradient(voxel, invDims) : vec3(0.0), dir, t, lit);
}

// Whether brick br can change the result given the state so far (exact: see empty_space.glsl).
bool brickIsSkippable(Brick br, float current, bool cvpPending) {
  if (kMode == kModeDvr || kMode == kModeIso) return br.visible < 0.5;
  if (kMode == kModeMip) return br.maxValue <= current;
  if (kMode == kModeMinIp) return br.minValue >= current;
  if (kMode == kModeCvp) return br.maxValue < u.window.w && br.maxValue <= current && !cvpPending;
  if (kMode == kModeXraySum) return br.visible < 0.5 || br.minValue == br.maxValue;
  return br.minValue == br.maxValue;  // XrayAverage: a constant brick adds its value per sample
}

// The iso search's bounds of the ray between lo and hi (distances from the first sample): x the
// largest value the field can take there, y how fast it can rise along the ray (physical per
// mm), z the per-voxel slope behind y. The segment is cut into pieces spanning at most a voxel on
// every axis; a point of a piece lies within half a voxel of its midpoint m, so every voxel its
// trilinear or nearest value reads lies in floor(m) - 1 .. floor(m) + 2 on each axis, inside the
// block of floor(m) and its neighbours, whose bounds surfaceBound holds. Along axis i the
// trilinear slope is an interpolation of neighbour differences (at most z per voxel), so the
// slope along the ray is at most z times the voxels it crosses per mm on each axis, summed.
vec3 segmentBound(vec3 voxelFirst, vec3 voxelDir, float lo, float hi, vec3 dims) {
  const vec3 span = abs(voxelDir) * (hi - lo);
  const int pieces = max(1, int(ceil(max(span.x, max(span.y, span.z)))));
  const ivec3 blocks = (ivec3(dims) + AF_BRICK_MARGIN - 1) / AF_BRICK_MARGIN;
  vec2 b = vec2(-3.4e38, 0.0);
  int i = 0;
  for (; i < pieces; ++i) {
    const vec3 m = voxelFirst + (lo + (float(i) + 0.5) * (hi - lo) / float(pieces)) * voxelDir;
    const ivec3 c = clamp(ivec3(floor(floor(m) / float(AF_BRICK_MARGIN))), ivec3(0), blocks - 1);
    b = max(b, surfaceBound[c.x + blocks.x * (c.y + blocks.y * c.z)]);
  }
  if (i < pieces) gLoopsCut = true;
  const float perMm = abs(voxelDir.x) + abs(voxelDir.y) + abs(voxelDir.z);
  // Nearest values jump (no slope bound); the cubic B-spline reads past the blocks (no bound).
  // Without skipping nothing is dropped: the whole search, to compare with.
  if (u.iso.y > 1.5 || kSkipping == 0) return vec3(3.4e38, 3.4e38, 0.0);
  return vec3(b.x, u.iso.y > 0.5 ? 3.4e38 : b.y * perMm, b.y);
}

const int kIsoSearchDepth = AF_ISO_SEARCH_DEPTH;

// The iso search of the ray between lo and hi (distances from the first sample), whose end
// values va, vb lie below the iso value (-3.4e38: not taken yet, read when needed): halving front
// to back, dropping every part where the bounds say the field cannot reach the iso value. True
// when a midpoint reaches it: bracket = (front, midpoint, value at the front).
bool isoSearch(vec3 voxelFirst, vec3 voxelDir, vec3 dims, vec3 invDims, float lo, float va, float hi, float vb,
               inout uint taken, out vec3 bracket) {
  bracket = vec3(0.0);
  const vec3 bound = segmentBound(voxelFirst, voxelDir, lo, hi, dims);
  if (bound.x < u.xray.w) return false;
  const float shortest = max(u.iso.x, (hi - lo) / 65536.0);
  // The sampler's 8-bit filter weights may move a value by 1/256 of a neighbour difference per
  // axis from the exact trilinear field, at the ends and inside: a margin of 3 % of the slope
  // (2 x 3 / 256 = 2.3 %).
  const float slack = 0.03 * bound.z;
  if (va < -3.0e38) {
    va = fieldAt(voxelFirst + lo * voxelDir, invDims);
    taken += 1u;
  }
  if (vb < -3.0e38) {
    vb = fieldAt(voxelFirst + hi * voxelDir, invDims);
    taken += 1u;
  }
  float a = lo;
  float ends[kIsoSearchDepth], endValues[kIsoSearchDepth];  // right ends, front to back
  ends[0] = hi;
  endValues[0] = vb;
  int top = 1;
  while (top > 0) {
    const float b = ends[top - 1], vEnd = endValues[top - 1];
    const bool possible = 0.5 * (va + vEnd + bound.y * (b - a)) + slack >= u.xray.w;
    if (!possible || b - a <= shortest || top == kIsoSearchDepth) {
      a = b;
      va = vEnd;
      --top;
      continue;
    }
    const float m = 0.5 * (a + b), vm = fieldAt(voxelFirst + m * voxelDir, invDims);
    taken += 1u;
    if (vm >= u.xray.w) {
      bracket = vec3(a, m, va);
      return true;
    }
    ends[top] = m;
    endValues[top] = vm;
    ++top;
  }
  if (top > 0) gLoopsCut = true;
  return false;
}

// Sample k's distance from the first sample kFirst (at tFirst), and the first sample at or past
// tFirst + fromFirst: on the uniform lattice in relative form, so float error does not grow with
// the distance of the ray's origin (an orthographic camera starts far behind the volume).
float offsetOf(int k, int kFirst, float tFirst, Lattice l) {
  return kAdaptive == 1 ? latticePosition(k, l) - tFirst : float(k - kFirst) * u.dims.w;
}
int firstSampleFrom(float fromFirst, int kFirst, float tFirst, Lattice l) {
  return kAdaptive == 1 ? int(ceil(latticeIndex(tFirst + fromFirst, l))) : kFirst + int(ceil(fromFirst / u.dims.w));
}

void main() {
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
    const Lattice lat = makeLattice(u.lattice);
    if (t0 <= t1) {
      if (kAdaptive == 1) {
        kFirst = int(ceil(latticeIndex(t0, lat)));
        kLast = int(floor(latticeIndex(t1, lat)));
      } else {
        latticeRange(t0, t1, h, kFirst, kLast);
      }
    }

    OverAccumulator acc = overBegin();
    CvpState cvp = cvpBegin();
    float scalar = kMode == kModeMip ? -3.4e38 : (kMode == kModeMinIp ? 3.4e38 : 0.0);
    float previous = -3.4e38, front = 0.0;
    bool haveFront = false, frontInvisible = false, hit = false;
    vec3 hitRgb = vec3(0.0);
    // Positions relative to the first sample (offsetOf).
    const float tFirst = kAdaptive == 1 ? latticePosition(kFirst, lat) : float(kFirst) * h;
    const vec3 voxelFirst = voxelOrigin + tFirst * voxelDir;
    int k = kFirst;
    int hitK = -1;  // iso: the first sample at or above the iso value
    // iso: the bracket of the crossing (distances from the first sample) and the value at its
    // front (-3.4e38: not taken); with refinement it may be a sub-interval of [t_k-1, t_k].
    float hitLo = 0.0, hitHi = 0.0, hitVLo = -3.4e38;
    bool stopped = false;  // the mode's result found, or DVR opaque
    int brickLast = kFirst - 1;  // last sample of the visible brick the ray is in (none yet)
    bool sampleInvisible = false;  // the current sample lies in a brick the mode hides
    // One loop, one jump or one sample per pass: in a vector of lanes (llvmpipe's 8, a GPU's
    // subgroup) every lane makes progress every pass, where a loop nested per brick would make
    // lanes that jump wait for lanes that sample. The grid is read once per brick entered.
    while (k <= kLast) {
      if (kSkipping == 1 && k > brickLast) {
        const vec3 voxelK = voxelFirst + offsetOf(k, kFirst, tFirst, lat) * voxelDir;
        const ivec3 b = brickOf(voxelK, u.bricks.xyz);
        const Brick br = bricks[brickIndex(b, u.bricks.xyz)];
        const float exitFromFirst = brickExit(voxelFirst, voxelDir, b, 0);
        // The last lattice sample before the brick's exit (at least k: float rounding may put
        // sample k itself on the far side of the boundary).
        brickLast = clamp(firstSampleFrom(exitFromFirst, kFirst, tFirst, lat) - 1, k, kLast);
        sampleInvisible = false;
        if (brickIsSkippable(br, kMode == kModeCvp ? cvp.best : scalar, cvp.candidate > -3.0e38)) {
          // A hidden brick with a distance d > 1 sits in a cube of hidden bricks of radius
          // d - 1: jump to where the ray leaves the cube (state-independent criteria only).
          const bool hidden = br.visible < 0.5 && (kMode == kModeDvr || kMode == kModeIso || kMode == kModeXraySum);
          const int radius = hidden ? max(int(br.distance) - 1, 0) : 0;
          const float jumpFromFirst = radius > 0 ? brickExit(voxelFirst, voxelDir, b, radius) : exitFromFirst;
          const int kNext = clamp(firstSampleFrom(jumpFromFirst, kFirst, tFirst, lat), k + 1, kLast + 1);
          if (kClassification == kClassPreintegrated && kMode == kModeDvr) {
            // A segment may be dropped only when both its ends lie in hidden bricks: the ray
            // runs through adjacent bricks whose ranges (margins included) overlap, so the
            // values between the ends stay in their union, where the function is zero. The
            // segment into a hidden brick from a visible one is composited; the last sample
            // before the jump's end is kept as the front of the segment that follows.
            sampleInvisible = true;
            if ((!haveFront || frontInvisible) && kNext - 1 > k) {
              // The front sample is needed only if the ray enters a visible brick next: when
              // the brick at kNext is hidden too, that segment is dropped as well.
              const bool nextHidden = kNext <= kLast &&
                  bricks[brickIndex(brickOf(voxelFirst + offsetOf(kNext, kFirst, tFirst, lat) * voxelDir, u.bricks.xyz),
                                    u.bricks.xyz)].visible < 0.5;
              haveFront = false;
              if (nextHidden) {
                skipped += uint(kNext - k);
                k = kNext;
                continue;
              }
              skipped += uint(kNext - 1 - k);
              k = kNext - 1;
            }
            brickLast = k;  // this one sample, then look at the grid again
          } else {
            if (kMode == kModeXrayAverage || (kMode == kModeXraySum && br.visible > 0.5)) {
              const float n = float(kNext - k);  // a constant brick: n samples of its value
              scalar += kMode == kModeXrayAverage ? n * br.minValue : n * max(0.0, u.xray.x * br.minValue + u.xray.y) * h;
            }
            skipped += uint(kNext - k);
            k = kNext;
            previous = -3.4e38;  // the sample before the next one was not taken
            continue;
          }
        }
      }
      const float dt = offsetOf(k, kFirst, tFirst, lat);  // from the first sample: see above
      const float t = tFirst + dt;
      const vec3 voxel = voxelFirst + dt * voxelDir;
      const float hk = kAdaptive == 1 ? latticeThickness(k, t, lat) : h;  // this sample's thickness
      taken += 1u;
      bool done = false;
      if (kMode == kModeDvr && kClassification == kClassPre) {
        const vec4 c = kInterpolation == kInterpNearest
                           ? texelFetch(classifiedTex, clamp(ivec3(floor(voxel + 0.5)), ivec3(0), ivec3(dims) - 1), 0)
                           : textureLod(classifiedTex, (voxel + 0.5) * invDims, 0.0);
        const float alpha = oneMinusExpNeg(c.a * hk);
        if (alpha > 0.0) overAdd(acc, shadeSample(c.rgb / c.a, voxel, invDims, dir, t, kShading == 1), alpha, c.a * hk);
      } else {
        const float value = fieldAt(voxel, invDims);
        if (kMode == kModeDvr && kClassification == kClassPost) {
          vec4 e = tableLookup(tfTable, tfCoord(value));
          // A 2-D function reads the gradient anyway: shading reuses it.
          const vec3 gradient = kGradientTf != 0 ? worldGradient(voxel, invDims) : vec3(0.0);
          if (kGradientTf != 0) {
            const float g = length(gradient);
            if ((kGradientTf & 1) != 0 && e.a > 0.0) e.a *= tableLookup(auxTable, g * u.gradientTf.x).r;
            if ((kGradientTf & 2) != 0) {
              const vec4 w = widgetLookup(widgetTable, vec2((value - u.gradientTf.y) * u.gradientTf.z, g * u.gradientTf.w));
              const float tau = e.a + w.a;
              if (w.a > 0.0) e = vec4((e.rgb * e.a + w.rgb) / tau, tau);
            }
          }
          const float alpha = oneMinusExpNeg(e.a * hk);
          if (alpha > 0.0) {
            const vec3 rgb = kGradientTf != 0 ? shadeWithGradient(e.rgb, gradient, dir, t, kShading == 1)
                                              : shadeSample(e.rgb, voxel, invDims, dir, t, kShading == 1);
            overAdd(acc, rgb, alpha, e.a * hk);
          }
        } else if (kMode == kModeDvr) {  // pre-integrated: the segment from the previous sample to this one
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
          done = cvp.found;
        } else if (kMode == kModeIso) {
          // The search between samples starts at the ray's entry: a point of its own, before
          // sample kFirst (render_settings.h).
          const bool search = u.iso.x > 0.0;
          const float entry = t0 - tFirst;
          bool entryHit = false;
          if (search && k == kFirst) {
            previous = fieldAt(voxelFirst + entry * voxelDir, invDims);
            taken += 1u;
            entryHit = previous >= u.xray.w;
          }
          const float lo = k > kFirst ? offsetOf(k - 1, kFirst, tFirst, lat) : (search ? entry : dt);
          vec3 bracket;
          if (entryHit) {
            hitK = k;
            hitLo = hitHi = entry;
            done = true;
          } else if (value >= u.xray.w) {
            hitK = k;
            hitLo = lo;
            hitHi = dt;
            hitVLo = previous;
            done = true;
          } else if (search && isoSearch(voxelFirst, voxelDir, dims, invDims, lo, previous, dt, value, taken, bracket)) {
            hitK = k;
            hitLo = bracket.x;
            hitHi = bracket.y;
            hitVLo = bracket.z;
            done = true;
          }
        }
        if (!done) previous = value;
      }
      if (kMode == kModeDvr && acc.transmittance < u.background.w) done = true;
      if (done) {
        stopped = true;
        break;
      }
      ++k;
    }
    if (k <= kLast && !stopped) gLoopsCut = true;

    if (kMode == kModeIso && hitK < 0 && u.iso.x > 0.0 && kFirst <= kLast) {
      // The search's last piece: from the last sample to the ray's exit, a point of its own.
      const float last = offsetOf(kLast, kFirst, tFirst, lat), exit = t1 - tFirst;
      if (segmentBound(voxelFirst, voxelDir, last, exit, dims).x >= u.xray.w) {
        const float vExit = fieldAt(voxelFirst + exit * voxelDir, invDims);
        taken += 1u;
        vec3 bracket;
        if (vExit >= u.xray.w) {
          hitK = kLast;
          hitLo = last;
          hitHi = exit;
          hitVLo = previous;
        } else if (isoSearch(voxelFirst, voxelDir, dims, invDims, last, previous, exit, vExit, taken, bracket)) {
          hitK = kLast;
          hitLo = bracket.x;
          hitHi = bracket.y;
          hitVLo = bracket.z;
        }
      }
    }

    if (kMode == kModeIso && hitK >= 0) {
      // The crossing: bisection of the bracket, then the secant through its ends. After a
      // skipped brick the front sample was not taken: evaluate it.
      float hitFromFirst = hitHi;
      if (hitHi > hitLo) {
        float lo = hitLo, hi = hitHi, vHi = fieldAt(voxelFirst + hi * voxelDir, invDims);
        float vLo = hitVLo > -3.0e38 ? hitVLo : fieldAt(voxelFirst + lo * voxelDir, invDims);
        int i = 0;
        for (; i < int(u.surface.w); ++i) {
          const float mid = 0.5 * (lo + hi);
          const float vm = fieldAt(voxelFirst + mid * voxelDir, invDims);
          if (vm >= u.xray.w) { hi = mid; vHi = vm; } else { lo = mid; vLo = vm; }
        }
        if (i < int(u.surface.w)) gLoopsCut = true;
        hitFromFirst = vHi > vLo ? lo + (hi - lo) * clamp((u.xray.w - vLo) / (vHi - vLo), 0.0, 1.0) : hi;
      }
      const vec3 hitVoxel = voxelFirst + hitFromFirst * voxelDir;
      hitRgb = shadeSample(u.surface.rgb, hitVoxel, invDims, dir, tFirst + hitFromFirst, true);
      hit = true;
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
    // Per pixel, summed on the CPU: a per-workgroup sum would need barrier(), which makes
    // llvmpipe run the whole kernel as coroutines.
    pixelSamples[pix.y * u.counts.y + pix.x] = uvec2(gLoopsCut ? taken | AF_RAY_CUT_FLAG : taken, skipped);
  }
}

// Sampling of a scalar volume texture (render/volume/render_settings.h, "Values"): nearest,
// trilinear and tricubic B-spline with clamp-to-edge addressing, and gradients of the
// interpolated field by central differences or the Sobel operator, in voxel units.
// Texture coordinates follow Vulkan's texel-centre convention, tc = (voxel + 1/2) / dims.
#ifndef AF_VOLUME_SAMPLE_GLSL
#define AF_VOLUME_SAMPLE_GLSL

const int kInterpNearest = 0;
const int kInterpLinear = 1;
const int kInterpCubic = 2;

// The voxel at floor(p + 1/2), clamped: texelFetch, so the sampler's filter does not matter.
float sampleNearest(sampler3D tex, vec3 voxel) {
  const ivec3 size = textureSize(tex, 0);
  const ivec3 v = clamp(ivec3(floor(voxel + 0.5)), ivec3(0), size - 1);
  return texelFetch(tex, v, 0).r;
}

float sampleLinear(sampler3D tex, vec3 voxel, vec3 invDims) {
  return textureLod(tex, (voxel + 0.5) * invDims, 0.0).r;
}

// Cubic B-spline from 8 trilinear fetches (Sigg and Hadwiger, GPU Gems 2 ch. 20): per axis the
// four weights w0..w3 pair into two linear fetches at offsets h0 = -1 + w1 / (w0 + w1) and
// h1 = 1 + w3 / (w2 + w3) from the voxel floor(p), weighted g0 = w0 + w1, g1 = w2 + w3.
// Clamp-to-edge of the linear sampler gives the clamp-to-edge B-spline exactly, as long as
// the fetch positions are not clamped across a texel boundary: they stay within [-1, n] in
// voxels, where clamping reproduces the edge value for both texels it blends.
float sampleCubic(sampler3D tex, vec3 voxel, vec3 invDims) {
  const vec3 base = floor(voxel);
  const vec3 f = voxel - base;
  const vec3 f2 = f * f, f3 = f2 * f;
  const vec3 w0 = (1.0 - 3.0 * f + 3.0 * f2 - f3) / 6.0;
  const vec3 w1 = (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0;
  const vec3 w2 = (1.0 + 3.0 * f + 3.0 * f2 - 3.0 * f3) / 6.0;
  const vec3 w3 = f3 / 6.0;
  const vec3 g0 = w0 + w1, g1 = w2 + w3;
  const vec3 p0 = (base - 1.0 + w1 / g0 + 0.5) * invDims;
  const vec3 p1 = (base + 1.0 + w3 / g1 + 0.5) * invDims;
  const float c000 = textureLod(tex, vec3(p0.x, p0.y, p0.z), 0.0).r;
  const float c100 = textureLod(tex, vec3(p1.x, p0.y, p0.z), 0.0).r;
  const float c010 = textureLod(tex, vec3(p0.x, p1.y, p0.z), 0.0).r;
  const float c110 = textureLod(tex, vec3(p1.x, p1.y, p0.z), 0.0).r;
  const float c001 = textureLod(tex, vec3(p0.x, p0.y, p1.z), 0.0).r;
  const float c101 = textureLod(tex, vec3(p1.x, p0.y, p1.z), 0.0).r;
  const float c011 = textureLod(tex, vec3(p0.x, p1.y, p1.z), 0.0).r;
  const float c111 = textureLod(tex, vec3(p1.x, p1.y, p1.z), 0.0).r;
  const float c00 = g0.x * c000 + g1.x * c100, c10 = g0.x * c010 + g1.x * c110;
  const float c01 = g0.x * c001 + g1.x * c101, c11 = g0.x * c011 + g1.x * c111;
  return g0.z * (g0.y * c00 + g1.y * c10) + g1.z * (g0.y * c01 + g1.y * c11);
}

// The texture value (not yet rescaled) at a voxel coordinate by the chosen interpolation.
float sampleVolume(sampler3D tex, vec3 voxel, vec3 invDims, int interpolation) {
  if (interpolation == kInterpNearest) return sampleNearest(tex, voxel);
  if (interpolation == kInterpCubic) return sampleCubic(tex, voxel, invDims);
  return sampleLinear(tex, voxel, invDims);
}

// d value / d voxel by central differences of the interpolated field at +-1 voxel.
vec3 gradientCentral(sampler3D tex, vec3 voxel, vec3 invDims, int interpolation) {
  return 0.5 * vec3(sampleVolume(tex, voxel + vec3(1, 0, 0), invDims, interpolation) -
                        sampleVolume(tex, voxel - vec3(1, 0, 0), invDims, interpolation),
                    sampleVolume(tex, voxel + vec3(0, 1, 0), invDims, interpolation) -
                        sampleVolume(tex, voxel - vec3(0, 1, 0), invDims, interpolation),
                    sampleVolume(tex, voxel + vec3(0, 0, 1), invDims, interpolation) -
                        sampleVolume(tex, voxel - vec3(0, 0, 1), invDims, interpolation));
}

// The 3 x 3 x 3 Sobel operator on voxel-spaced samples: derivative (-1, 0, 1) along the axis,
// smoothing (1, 2, 1) across it, normalised (sum of |weights| per side 16, spacing 2) so that
// a linear field's gradient comes out exactly.
vec3 gradientSobel(sampler3D tex, vec3 voxel, vec3 invDims, int interpolation) {
  vec3 g = vec3(0.0);
  for (int k = -1; k <= 1; ++k)
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) {
        if (i == 0 && j == 0 && k == 0) continue;
        const float v = sampleVolume(tex, voxel + vec3(i, j, k), invDims, interpolation);
        const vec3 weight = vec3((2 - abs(j)) * (2 - abs(k)), (2 - abs(i)) * (2 - abs(k)), (2 - abs(i)) * (2 - abs(j)));
        g += vec3(i, j, k) * weight * v;
      }
  return g / 32.0;
}

#endif

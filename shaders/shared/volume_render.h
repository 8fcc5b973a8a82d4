// Per-frame uniforms of the volume ray caster (shaders/volume/raycast.comp) and the brick size
// of the empty-space grid, shared with C++ (render/volume/volume_raycaster.cpp). std140 with
// only vec4/ivec4/mat4 members, each scalar named in its comment (EXAMPLES.md 6). The meaning of
// every quantity is defined in render/volume/render_settings.h.
#ifndef AF_SHARED_VOLUME_RENDER_H
#define AF_SHARED_VOLUME_RENDER_H
#include "shared/glsl_compat.h"

// Voxels per brick edge of the empty-space grid, and the margin of voxels beyond each brick
// whose values its min/max includes: a cubic B-spline sample anywhere in the brick reads up to
// two voxels past it (trilinear one), so the brick's range bounds every sample taken inside it.
#define AF_BRICK_SIZE 4
#define AF_BRICK_MARGIN 2  // must divide AF_BRICK_SIZE (block_range.comp tiles bricks by it)
// Entries of the 1-D transfer-function table (value -> rgb, tau), fine enough that its linear
// interpolation is within 1e-4 of the exact piecewise-linear function for the presets.
#define AF_TF_TABLE_SIZE 4096
// Workgroup of the image kernels (8 x 8 = the 64 invocations a subgroup of 8 fills 8 times).
#define AF_IMAGE_GROUP_SIZE 8
// Set in a pixel's sample count when the ray caster's loops ended before the ray was done
// (llvmpipe ends an invocation's loops after 65535 iterations in all: raycast.comp).
#define AF_RAY_CUT_FLAG 0x80000000u
// The iso search's stack of right ends (raycast.comp and its reference, reference_march.cpp):
// intervals halve at most 16 times (render_settings.h kIsoSearchSplit), so at most 17 are open.
#define AF_ISO_SEARCH_DEPTH 18

AF_NAMESPACE_BEGIN
struct VolumeRenderUniforms {
  // The camera's ray grid resampled to the target (geometry/camera.h), world mm.
  vec4 origin00;         // w: near distance (mm)
  vec4 originDi;
  vec4 originDj;
  vec4 direction00;
  vec4 directionDi;
  vec4 directionDj;
  mat4 voxelFromWorld;   // volume voxel coordinates (centres at integers)
  mat4 worldGradientFromVoxelGradient;  // transpose of voxelFromWorld's 3x3 (w row/col 0)
  vec4 dims;             // xyz: voxels per axis; w: step (mm)
  vec4 valueMap;         // x, y: physical = texel * x + y; z, w: tf coordinate = (physical - z) * w
  vec4 window;           // x: low, y: 1 / (high - low), z: miss value, w: CVP threshold
  vec4 shading;          // x: ambient, y: diffuse, z: specular, w: shininess
  vec4 shading2;         // x: min gradient per mm, y: depth shading strength, z: depth near, w: depth far
  vec4 background;       // rgb; w: early-termination transmittance
  vec4 xray;             // x: mu per value, y: mu offset, z: pre-integration segment length (mm), w: iso value
  vec4 surface;          // rgb: iso-surface colour; w: bisection steps
  vec4 gradientTf;       // x: 1 / |gradient| per mm of the factor table's last entry (first: 0);
                         // widgets: y the table's first value, z 1 / its value range, w 1 / its largest |gradient|
  vec4 clipPlanes[6];    // world n . x <= w
  vec4 lattice;          // adaptive sampling: x: step h, y: full-resolution distance a, z: largest step, w: opacity correction (1/0)
  ivec4 counts;          // x: clip planes, y: target width, z: target height, w: unused
  ivec4 bricks;          // xyz: bricks per axis; w: unused
  vec4 iso;              // x: the search between samples: shortest interval (mm), 0: off; y: what the
                         // bounds cover: 0 linear (value and slope), 1 nearest (value), 2 cubic (none)
};
AF_NAMESPACE_END
#endif

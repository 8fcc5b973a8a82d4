// Per-frame uniforms of the view-aligned texture slicer (shaders/volume/slice_volume.*; C++:
// render/volume/volume_slicer.cpp). std140, vec4/mat4 only.
#ifndef AF_SHARED_VOLUME_SLICING_H
#define AF_SHARED_VOLUME_SLICING_H
#include "shared/glsl_compat.h"
AF_NAMESPACE_BEGIN
struct VolumeSliceUniforms {
  mat4 clipFromWorld;            // the camera's, for the target's pixel grid
  mat4 voxelFromWorld;           // volume voxel coordinates (centres at integers)
  mat4 worldGradientFromVoxelGradient;
  vec4 eye;                      // xyz: the camera's view point; w: 1 for an orthographic camera
  vec4 forward;                  // xyz: unit view direction (slice normal); w: slice spacing h (mm)
  vec4 dims;                     // xyz: voxels per axis; w: pre-integration segment length D (mm)
  vec4 valueMap;                 // x, y: physical = texel * x + y; z, w: u = (physical - z) * w
  vec4 shading;                  // ambient, diffuse, specular, shininess
  vec4 shading2;                 // x: min gradient, y: depth shading, z: depth near, w: depth far
  vec4 lattice;                  // adaptive slices: x: h, y: full-resolution distance a (0: uniform), z: largest step, w: opacity correction
};
AF_NAMESPACE_END
#endif

// Push constants of the DRR kernel (shaders/render/drr.comp), 128 bytes (the portable
// push-constant minimum). Ray geometry is given twice: in voxel coordinates (box test against
// the grid's outer faces, texture lookups) and in world mm (segment lengths).
#ifndef AF_SHARED_DRR_H
#define AF_SHARED_DRR_H
#include "shared/glsl_compat.h"
AF_NAMESPACE_BEGIN
struct DrrPush {
  vec4 sourceVoxel;  // xyz: focal spot (voxel coordinates); w: nominal step in mm
  vec4 pixelVoxel;   // xyz: pixel (0, 0) centre (voxel coordinates); w: muScale
  vec4 duVoxel;      // xyz: step per pixel along a row (voxel coordinates); w: muOffset
  vec4 dvVoxel;      // xyz: step per pixel down a column (voxel coordinates)
  vec4 rayMm;        // xyz: pixel (0, 0) centre minus focal spot, world mm
  vec4 duMm;         // xyz: world step per pixel along a row
  vec4 dvMm;         // xyz: world step per pixel down a column
  ivec2 size;        // detector width, height
  float pad0;
  float pad1;
};
AF_NAMESPACE_END
#endif

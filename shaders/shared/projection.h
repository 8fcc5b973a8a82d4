// Push constants of the parallel projection kernel (shaders/render/project.comp).
// Positions and steps are in normalized texture coordinates ([0,1]^3 covers the grid's outer
// faces), so the kernel samples with hardware trilinear filtering directly.
#ifndef AF_SHARED_PROJECTION_H
#define AF_SHARED_PROJECTION_H
#include "shared/glsl_compat.h"
AF_NAMESPACE_BEGIN
struct ProjectionPush {
  vec4 origin;  // texture coordinate of pixel (0, 0)'s ray at sample index 0
  vec4 du;      // texture-space step per pixel along a row
  vec4 dv;      // texture-space step per pixel down a column
  vec4 step;    // texture-space step between samples
  ivec2 size;   // output width, height
  float valueScale;   // physical value = sample * valueScale + valueOffset
  float valueOffset;
  float missValue;    // value of rays that meet no sample
  float pad0;
  float pad1;
  float pad2;
};
AF_NAMESPACE_END
#endif

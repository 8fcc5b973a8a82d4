// Per-frame uniforms of the fusion render pass (std140; only vec4/mat4 members so the C++ and
// GLSL layouts agree without padding rules). One buffer serves every subpass.
#ifndef AF_SHARED_FUSION_H
#define AF_SHARED_FUSION_H
#include "shared/glsl_compat.h"
AF_NAMESPACE_BEGIN
struct FusionUniforms {
  mat4 clipFromWorld;        // C-arm view + projection (Vulkan clip, depth 0..1)
  mat4 textureFromWorld;     // fixed (3DRA) world -> soft-tissue texture coordinates
  vec4 sourceMm;             // X-ray focal spot (headlight for the mesh shading)
  vec4 meshColor;            // rgb (premultiplied, alpha 1), a: ambient term
  vec4 valueToTf;            // x: scale, y: offset mapping the texture sample to tf coordinate;
                             // z: segment length D of the pre-integrated table (mm)
  vec4 sliceParams;          // xyz: central-ray direction (source to detector), w: slice spacing mm
  vec4 framebuffer;          // x: width, y: height
  // Fluoroscopy blend per stencil region r = background (0), vessel (1), slab (2):
  //   out = layerWeight[r] * layer + fluoroWeight[r] * fluoro_r, with fluoro_r the processed
  //   (temporally smoothed, sharpened) frame where useProcessed[r] > 0.5, else the raw frame.
  vec4 layerWeight;          // x, y, z for regions 0, 1, 2
  vec4 fluoroWeight;
  vec4 useProcessed;
  vec4 fluoroTint;           // rgb multiplier of the grey fluoroscopy value
  vec4 fluoroFilter;         // x: weight a of the new frame in the recursive filter (1: reset),
                             // y: unsharp-mask gain k, z: 1 when this frame brings a new image
};
AF_NAMESPACE_END
#endif

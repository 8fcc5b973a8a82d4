// Push constants of the fluoroscopy processing kernel (shaders/render/fluoro_process.comp).
#ifndef AF_SHARED_FLUORO_H
#define AF_SHARED_FLUORO_H
#include "shared/glsl_compat.h"
AF_NAMESPACE_BEGIN
struct FluoroPush {
  ivec2 size;            // frame width, height
  float temporalWeight;  // weight of the new frame in the recursive filter (1: no memory)
  float sharpenAmount;   // unsharp-mask gain k
};
AF_NAMESPACE_END
#endif

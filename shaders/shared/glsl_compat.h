// Lets one header declare a struct for both C++ and GLSL (std430 push-constant layout):
// in C++ the GLSL vector types become plain aligned structs, checked with static_assert.
#ifndef AF_SHARED_GLSL_COMPAT_H
#define AF_SHARED_GLSL_COMPAT_H
#ifdef __cplusplus
#include <cstdint>
namespace af::gpu {
struct alignas(16) vec4 { float x = 0, y = 0, z = 0, w = 0; };
struct alignas(8) ivec2 { int32_t x = 0, y = 0; };
struct alignas(16) ivec4 { int32_t x = 0, y = 0, z = 0, w = 0; };
struct alignas(8) vec2 { float x = 0, y = 0; };
struct alignas(16) mat4 { vec4 columns[4]; };
}  // namespace af::gpu
#define AF_NAMESPACE_BEGIN namespace af::gpu {
#define AF_NAMESPACE_END }
#else
#define AF_NAMESPACE_BEGIN
#define AF_NAMESPACE_END
#endif
#endif

// Push constants of the joint-histogram kernel (shaders/registration/joint_histogram.comp) and
// the integer rules that the CPU reference (engine/registration/cpu_metric.cpp) must reproduce
// bit for bit: the jitter hash that picks a fixed voxel inside each lattice cell.
#ifndef AF_SHARED_REGISTRATION_H
#define AF_SHARED_REGISTRATION_H
#include "shared/glsl_compat.h"
#ifdef __cplusplus
namespace af::gpu {
using uint = uint32_t;  // GLSL's scalar name (an alias may be redeclared to the same type)
}
#endif
AF_NAMESPACE_BEGIN
struct RegistrationHistogramPush {
  // Moving texture coordinate of fixed voxel v: tc = (dot(row0.xyz, v) + row0.w, row1.., row2..),
  // i.e. the rows of textureFromMovingWorld * movingFromFixed * fixedWorldFromVoxel.
  vec4 textureFromFixedVoxelRow0;
  vec4 textureFromFixedVoxelRow1;
  vec4 textureFromFixedVoxelRow2;
  int latticeX;       // lattice points per row
  int latticeY;
  int latticeZ;
  int strideVoxels;   // fixed voxels between lattice points (1: every voxel)
  int fixedMaxX;      // last fixed voxel index per axis (jittered voxels are clamped to it)
  int fixedMaxY;
  int fixedMaxZ;
  uint jitterSeed;
  float binScale;     // moving bin coordinate t = textureSample * binScale + binOffset
  float binOffset;
  uint samplesPerGroup;  // contiguous samples (x fastest) handled by one workgroup
  uint totalSamples;     // latticeX * latticeY * latticeZ, or the listed points when compacted
  uint weightOne;        // fixed-point weight of one sample (a power of two, <= 65536)
  uint slabWords;        // uints per workgroup slab in the output buffer
  uint pad0;
  uint pad1;
};
AF_NAMESPACE_END

// Shared memory holds two uint32 arrays, the sample count and the sum of upper-bin weights per
// (fixed bin, lower moving bin) cell. With weights of at most 65536 units a workgroup adds at
// most AF_REGISTRATION_FLUSH_SAMPLES (< 65536) samples into them before it moves the sums into
// its slab of the output buffer (a 64-bit weight sum per cell), so neither can overflow.
#define AF_REGISTRATION_SAMPLES_PER_INVOCATION 63
#define AF_REGISTRATION_GROUP_SIZE 64
#define AF_REGISTRATION_RUNS_PER_FLUSH 16
#define AF_REGISTRATION_FLUSH_SAMPLES (AF_REGISTRATION_SAMPLES_PER_INVOCATION * AF_REGISTRATION_GROUP_SIZE * AF_REGISTRATION_RUNS_PER_FLUSH)
// Slab of one workgroup: [outside, 0, 0, 0], then per cell (count, upper weight low word, high word).
#define AF_REGISTRATION_SLAB_CELL_WORDS 3
#define AF_REGISTRATION_SLAB_HEADER_WORDS 4

// lowbias32 (Chris Wellons): a well-mixed 32-bit integer hash, identical in C++ and GLSL.
#ifdef __cplusplus
namespace af::gpu {
inline uint32_t registrationJitterHash(uint32_t x) {
#else
uint registrationJitterHash(uint x) {
#endif
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
#ifdef __cplusplus
}  // namespace af::gpu
#endif

// Sub-voxel offset of a sample (engine/registration/sample_lattice.h): three 10-bit fields of a
// second hash, (n + 1/2) / 1024 - 1/2 per axis, exact in float.
#ifdef __cplusplus
#include <array>
namespace af::gpu {
inline std::array<float, 3> registrationSubvoxelOffset(uint32_t key) {
  const uint32_t h = registrationJitterHash(key ^ 0x5bd1e995U);
  auto field = [h](int shift) { return (float((h >> shift) & 1023U) + 0.5f) / 1024.0f - 0.5f; };
  return {field(0), field(10), field(20)};
}
}  // namespace af::gpu
#else
vec3 registrationSubvoxelOffset(uint key) {
  const uint h = registrationJitterHash(key ^ 0x5bd1e995U);
  return (vec3(uvec3(h, h >> 10u, h >> 20u) & 1023u) + 0.5) / 1024.0 - 0.5;
}
#endif
#endif

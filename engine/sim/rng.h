// Deterministic random numbers for the phantoms. std::mt19937 is portable but the std::
// distributions are implementation-defined, so every value here is derived from splitmix64
// with our own mappings: the same seed gives the same bits with any compiler or library.
// Per-voxel noise is a pure function of (seed, linear voxel index), which is what makes the
// output independent of how the volume is split over threads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/math.h"

namespace af::sim {

// One splitmix64 step (Steele, Lea, Flood 2014): a bijective 64-bit mixer with full avalanche.
constexpr uint64_t splitmix64Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Counter-based hash: independent streams per (seed, index) without shared state.
constexpr uint64_t hashIndex(uint64_t seed, uint64_t index) {
  return splitmix64Mix(splitmix64Mix(seed + 0x9e3779b97f4a7c15ull) ^ (index * 0xd1b54a32d192ed03ull));
}

// Uniform in (0, 1]: never 0, so log() in Box-Muller stays finite. 53 bits of mantissa.
inline double unitOpenZero(uint64_t bits) { return (double(bits >> 11) + 1.0) * 0x1.0p-53; }
// Uniform in [0, 1).
inline double unitHalfOpen(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

// Two independent standard normals from one 64-bit hash split into two 32-bit uniforms.
// 32 bits per uniform bounds the tail at about 6.7 sigma, plenty for image noise.
inline Vec2 normalPairFromBits(uint64_t bits) {
  const double u1 = (double(bits >> 32) + 1.0) * 0x1.0p-32;  // (0, 1]
  const double u2 = double(bits & 0xffffffffull) * 0x1.0p-32;  // [0, 1)
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * kPi * u2;
  return {r * std::cos(a), r * std::sin(a)};
}

// Sequential stream for building the anatomy (vessel tree layout), seeded once.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ull;
    return splitmix64Mix(state_);
  }
  double uniform01() { return unitHalfOpen(next()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  double normal() { return normalPairFromBits(next()).x; }
  // Uniformly distributed unit vector (Archimedes: z uniform in [-1, 1], azimuth uniform).
  Vec3 unitVector() {
    const double z = uniform(-1.0, 1.0), phi = uniform(0.0, 2.0 * kPi);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
  // Uniform point in the ball of the given radius (cube-root radius for uniform volume density).
  Vec3 pointInBall(double radius) { return unitVector() * (radius * std::cbrt(uniform01())); }

 private:
  uint64_t state_;
};

}  // namespace af::sim

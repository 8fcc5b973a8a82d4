// Analytic test shapes sampled as smooth implicit fields on a float volume: value = signed
// distance to the surface in mm, positive inside, so the iso-surface at 0 is the shape and
// linear interpolation along grid edges is accurate to second order.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "core/volume.h"

namespace af::seg::test {

// Samples f(world point) on a float grid placed by worldFromVoxel.
inline Volume sampleField(const Dims3& dims, const Mat4& worldFromVoxel, const std::function<double(const Vec3&)>& f) {
  auto created = Volume::create(dims, VoxelType::Float32, worldFromVoxel);
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  float* d = v.data<float>();
  for (int64_t k = 0; k < dims.z; ++k)
    for (int64_t j = 0; j < dims.y; ++j)
      for (int64_t i = 0; i < dims.x; ++i)
        d[v.index(i, j, k)] = float(f(transformPoint(worldFromVoxel, Vec3(double(i), double(j), double(k)))));
  return v;
}

inline std::function<double(const Vec3&)> sphereField(const Vec3& centerMm, double radiusMm) {
  return [=](const Vec3& p) { return radiusMm - glm::length(p - centerMm); };
}

// Torus around the z axis through centerMm: major radius R, tube radius r.
inline std::function<double(const Vec3&)> torusField(const Vec3& centerMm, double majorMm, double minorMm) {
  return [=](const Vec3& p) {
    const Vec3 q = p - centerMm;
    const double ring = std::sqrt(q.x * q.x + q.y * q.y) - majorMm;
    return minorMm - std::sqrt(ring * ring + q.z * q.z);
  };
}

constexpr double kPiTest = 3.14159265358979323846;

}  // namespace af::seg::test

// Volumes and settings shared by the reference renderer's closed-form tests.
#pragma once

#include <catch2/catch.hpp>
#include <functional>

#include "core/volume.h"
#include "render/reference/reference_ray_caster.h"
#include "render/transfer_function.h"
#include "render/volume/render_settings.h"

namespace af::render::reference::test {

// A float volume with voxel (i, j, k) = value(i, j, k), placed by worldFromVoxel. Tests keep the
// values exactly representable in float where they compare to 1e-12.
inline Volume makeVolume(const Dims3& dims, const Mat4& worldFromVoxel,
                         const std::function<double(int64_t, int64_t, int64_t)>& value) {
  auto v = Volume::create(dims, VoxelType::Float32, worldFromVoxel);
  REQUIRE(v.ok());
  Volume vol = std::move(v).value();
  for (int64_t k = 0; k < dims.z; ++k)
    for (int64_t j = 0; j < dims.y; ++j)
      for (int64_t i = 0; i < dims.x; ++i) vol.setStored(vol.index(i, j, k), value(i, j, k));
  return vol;
}

// Unit voxels with voxel (0, 0, 0) at the origin: voxel coordinates are world mm.
inline Mat4 unitGrid() { return Mat4(1.0); }

// Colour rgb and extinction tau (1/mm) at every value.
inline TransferFunction constantTf(std::array<double, 3> rgb, double tauPerMm) {
  auto tf = TransferFunction::create({{-1e6, rgb, tauPerMm}, {1e6, rgb, tauPerMm}});
  REQUIRE(tf.ok());
  return tf.value();
}

inline VolumeRenderSettings settingsFor(CompositeMode mode, double stepMm) {
  VolumeRenderSettings s;
  s.mode = mode;
  s.stepMm = stepMm;
  s.earlyTerminationTransmittance = 0.0;  // closed forms integrate the whole ray
  return s;
}

inline std::array<double, 4> castOne(const Volume& volume, const VolumeRenderSettings& settings, const Vec3& origin,
                                     const Vec3& direction, double nearMm = 0.0, const ReferenceOptions& options = {}) {
  auto r = referenceRay(volume, origin, glm::normalize(direction), nearMm, settings, options);
  INFO((r.ok() ? std::string() : r.error().message));
  REQUIRE(r.ok());
  return r.value();
}

}  // namespace af::render::reference::test

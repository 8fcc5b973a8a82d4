// Internal to the reference renderer: one ray clipped to its lattice range, and the marches of
// the composite modes over it (render/volume/render_settings.h, "Rays" and "Modes"). The public
// entry points are in reference_ray_caster.h.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/math.h"
#include "render/reference/reference_ray_caster.h"
#include "render/reference/reference_sampling.h"
#include "render/slab_slices.h"
#include "render/volume/ray_lattice.h"
#include "render/volume/render_settings.h"

namespace af::render::reference {

// A ray after clipping: the lattice samples t_k (render/volume/ray_lattice.h) for k in
// [kFirst, kLast].
struct RaySpan {
  Vec3 originMm{0.0}, direction{0.0, 0.0, 1.0};  // world, unit direction
  Vec3 voxelOrigin{0.0}, voxelDirection{0.0};    // voxel coordinates; voxels per mm along the ray
  RayLattice lattice;
  int64_t kFirst = 0, kLast = -1;
  double tEnter = 0.0, tExit = -1.0;  // the clipped interval (tEnter > tExit: none)

  bool empty() const { return kFirst > kLast; }
  Vec3 voxelAt(double tMm) const { return voxelOrigin + tMm * voxelDirection; }
};

// Clips o + t d to the grid's outer faces (voxel [-1/2, n - 1/2]), every half-space n . x <= c
// and t >= nearMm, then takes the lattice range inside; span.empty() when nothing is left.
RaySpan clipRay(const Dims3& dims, const Mat4& voxelFromWorld, const std::vector<HalfSpace>& clipPlanes,
                const Vec3& originMm, const Vec3& unitDirection, double nearMm, const RayLattice& lattice);

// Everything a march reads besides the ray.
struct MarchContext {
  const ScalarGrid& grid;
  const ClassifiedGrid* classified;  // pre-classification only
  const VolumeRenderSettings& settings;
  const ReferenceOptions& options;
  const Mat3& worldGradientFromVoxelGradient;

  double value(const Vec3& voxel) const { return grid.sample(voxel, settings.interpolation); }
  Vec3 gradientWorld(const Vec3& voxel) const {
    return worldGradientFromVoxelGradient * grid.gradientVoxel(voxel, settings.interpolation, settings.gradient);
  }
  // Blinn-Phong when lit, then depth shading when its strength is positive.
  std::array<double, 3> shadeSample(const std::array<double, 3>& rgb, const Vec3& voxel, const Vec3& viewDir,
                                    double tMm, bool lit) const;
};

// Each returns the ray's rgba as castRay documents it and adds the lattice samples it took.
std::array<double, 4> marchDvr(const MarchContext& ctx, const RaySpan& ray, int64_t& samples);
std::array<double, 4> marchIso(const MarchContext& ctx, const RaySpan& ray, int64_t& samples);
// The scalar result of Mip, MinIp, XrayAverage, XraySum or Cvp (before the window).
double marchScalar(const MarchContext& ctx, const RaySpan& ray, int64_t& samples);

}  // namespace af::render::reference

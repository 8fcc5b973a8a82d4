// The volume classified by a transfer function, as picking and camera physics read it on the CPU
// in double: the physical value by trilinear interpolation (render/reference/reference_sampling.h,
// the same field the renderers sample), its extinction tau (per mm) from the exact transfer
// function, and the opacity of a voxel, 1 - exp(-tau(v) s) over the voxel's smallest spacing s.
#pragma once

#include "core/math.h"
#include "core/result.h"
#include "core/volume.h"
#include "render/reference/reference_sampling.h"
#include "render/transfer_function.h"

namespace af::angioscopy {

class OpacityField {
 public:
  static Result<OpacityField> create(const Volume& volume, const render::TransferFunction& tf);

  const Dims3& dims() const { return grid_.dims(); }
  double minSpacingMm() const { return minSpacingMm_; }
  const render::TransferFunction& transferFunction() const { return tf_; }

  Vec3 voxelOf(const Vec3& worldMm) const { return transformPoint(voxelFromWorld_, worldMm); }
  Vec3 worldOf(const Vec3& voxel) const { return transformPoint(worldFromVoxel_, voxel); }
  const Mat4& voxelFromWorld() const { return voxelFromWorld_; }
  // Inside the grid's outer faces (voxel coordinates [-1/2, n - 1/2]).
  bool contains(const Vec3& worldMm) const;

  double valueAt(const Vec3& worldMm) const { return grid_.linear(voxelOf(worldMm)); }
  double extinctionOf(double value) const;   // tau per mm
  double extinctionAt(const Vec3& worldMm) const { return extinctionOf(valueAt(worldMm)); }
  // The opacity of voxel (i, j, k) (clamped to the grid), and of the field at a point.
  double voxelOpacity(int64_t i, int64_t j, int64_t k) const;
  double opacityAt(const Vec3& worldMm) const;
  // The largest voxel opacity of the 2 x 2 x 2 voxels around a point (its trilinear cell): the
  // point can be no nearer an opaque voxel than this says.
  double cellOpacity(const Vec3& worldMm) const;
  // The value's gradient in world units (central differences of the trilinear field).
  Vec3 gradientAt(const Vec3& worldMm) const;

 private:
  render::reference::ScalarGrid grid_;
  render::TransferFunction tf_;
  Mat4 voxelFromWorld_{1.0}, worldFromVoxel_{1.0};
  Mat3 worldGradientFromVoxelGradient_{1.0};
  double minSpacingMm_ = 1.0;
};

}  // namespace af::angioscopy

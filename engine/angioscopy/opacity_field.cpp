#include "angioscopy/opacity_field.h"

#include <algorithm>
#include <cmath>

#include "render/volume/transfer_tables.h"

namespace af::angioscopy {

Result<OpacityField> OpacityField::create(const Volume& volume, const render::TransferFunction& tf) {
  if (volume.dims().count() <= 0) return makeError(ErrorCode::InvalidArgument, "angioscopy needs a non-empty volume");
  OpacityField f;
  f.grid_ = render::reference::ScalarGrid::fromVolume(volume);
  f.tf_ = tf;
  f.worldFromVoxel_ = volume.worldFromVoxel();
  f.voxelFromWorld_ = glm::inverse(f.worldFromVoxel_);
  f.worldGradientFromVoxelGradient_ = glm::transpose(Mat3(f.voxelFromWorld_));
  const Vec3 sp = volume.spacingMm();
  f.minSpacingMm_ = std::min({sp.x, sp.y, sp.z});
  return f;
}

bool OpacityField::contains(const Vec3& worldMm) const {
  const Vec3 v = voxelOf(worldMm);
  const Dims3& d = grid_.dims();
  for (int a = 0; a < 3; ++a)
    if (!(v[a] >= -0.5 && v[a] <= double(d[a]) - 0.5)) return false;
  return true;
}

double OpacityField::extinctionOf(double value) const { return render::evaluateTransferFunction(tf_, value)[3]; }

double OpacityField::voxelOpacity(int64_t i, int64_t j, int64_t k) const {
  const Dims3& d = grid_.dims();
  i = std::clamp<int64_t>(i, 0, d.x - 1);
  j = std::clamp<int64_t>(j, 0, d.y - 1);
  k = std::clamp<int64_t>(k, 0, d.z - 1);
  return -std::expm1(-extinctionOf(grid_.at(i + d.x * (j + d.y * k))) * minSpacingMm_);
}

double OpacityField::opacityAt(const Vec3& worldMm) const {
  return -std::expm1(-extinctionAt(worldMm) * minSpacingMm_);
}

double OpacityField::cellOpacity(const Vec3& worldMm) const {
  const Vec3 v = voxelOf(worldMm);
  const int64_t i = int64_t(std::floor(v.x)), j = int64_t(std::floor(v.y)), k = int64_t(std::floor(v.z));
  double o = 0.0;
  for (int c = 0; c < 8; ++c) o = std::max(o, voxelOpacity(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2)));
  return o;
}

Vec3 OpacityField::gradientAt(const Vec3& worldMm) const {
  return worldGradientFromVoxelGradient_ *
         grid_.gradientVoxel(voxelOf(worldMm), render::Interpolation::Linear, render::GradientOperator::CentralDifference);
}

}  // namespace af::angioscopy

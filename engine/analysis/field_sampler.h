// Reads the wall field (segmentation/half_maximum.h) whatever its voxel type: Float32 where the
// background varies, the volume's own type with a rescale onto the field where it does not.
// Values are physical (after the rescale): 0 background, 1 full lumen contrast, 0.5 the wall.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "core/volume.h"

namespace af::analysis {

class FieldSampler {
 public:
  explicit FieldSampler(const Volume& field)
      : v_(field), bytes_(field.bytes().data()), slope_(field.rescaleSlope()), intercept_(field.rescaleIntercept()) {}

  double at(int64_t index) const {
    switch (v_.type()) {
      case VoxelType::UInt8: return slope_ * double(bytes_[index]) + intercept_;
      case VoxelType::Int16: return slope_ * double(load<int16_t>(index)) + intercept_;
      case VoxelType::UInt16: return slope_ * double(load<uint16_t>(index)) + intercept_;
      case VoxelType::Float32: return slope_ * double(load<float>(index)) + intercept_;
    }
    return 0.0;
  }
  double at(int64_t i, int64_t j, int64_t k) const { return at(v_.index(i, j, k)); }

  // Trilinear at a continuous voxel coordinate, clamped to the edge voxels.
  double trilinear(const Vec3& voxel) const {
    switch (v_.type()) {
      case VoxelType::UInt8: return trilinearOf<uint8_t>(voxel);
      case VoxelType::Int16: return trilinearOf<int16_t>(voxel);
      case VoxelType::UInt16: return trilinearOf<uint16_t>(voxel);
      case VoxelType::Float32: return trilinearOf<float>(voxel);
    }
    return 0.0;
  }

  double atWorld(const Vec3& mm) const { return trilinear(transformPoint(v_.voxelFromWorld(), mm)); }

 private:
  // As at() per corner, with the voxel type's switch once per sample instead of per corner.
  template <typename T>
  double trilinearOf(const Vec3& voxel) const {
    const Dims3& d = v_.dims();
    const double x = std::clamp(voxel.x, 0.0, double(d.x - 1)), y = std::clamp(voxel.y, 0.0, double(d.y - 1)),
                 z = std::clamp(voxel.z, 0.0, double(d.z - 1));
    const int64_t x0 = std::min<int64_t>(int64_t(x), std::max<int64_t>(0, d.x - 2));
    const int64_t y0 = std::min<int64_t>(int64_t(y), std::max<int64_t>(0, d.y - 2));
    const int64_t z0 = std::min<int64_t>(int64_t(z), std::max<int64_t>(0, d.z - 2));
    const int64_t dx = std::min<int64_t>(1, d.x - 1 - x0), dy = d.x * std::min<int64_t>(1, d.y - 1 - y0),
                  dz = d.x * d.y * std::min<int64_t>(1, d.z - 1 - z0);
    const double wx = x - double(x0), wy = y - double(y0), wz = z - double(z0);
    const int64_t i = x0 + d.x * (y0 + d.y * z0);
    auto at = [&](int64_t idx) { return slope_ * double(load<T>(idx)) + intercept_; };
    const double c00 = at(i) + wx * (at(i + dx) - at(i));
    const double c10 = at(i + dy) + wx * (at(i + dy + dx) - at(i + dy));
    const double c01 = at(i + dz) + wx * (at(i + dz + dx) - at(i + dz));
    const double c11 = at(i + dy + dz) + wx * (at(i + dy + dz + dx) - at(i + dy + dz));
    const double c0 = c00 + wy * (c10 - c00), c1 = c01 + wy * (c11 - c01);
    return c0 + wz * (c1 - c0);
  }

  template <typename T>
  T load(int64_t index) const {
    T v;
    std::memcpy(&v, bytes_ + index * int64_t(sizeof(T)), sizeof(T));
    return v;
  }
  const Volume& v_;
  const uint8_t* bytes_;
  double slope_, intercept_;
};

}  // namespace af::analysis

// Volume: a 3-D grid of voxels in its native type, with its placement in patient RAS mm.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/input_range.h"
#include "core/math.h"
#include "core/result.h"

namespace af {

enum class VoxelType : uint8_t { UInt8, Int16, UInt16, Float32 };

size_t voxelTypeSize(VoxelType type);
const char* voxelTypeName(VoxelType type);
Result<VoxelType> voxelTypeFromName(const std::string& name);

struct Dims3 {
  int64_t x = 0, y = 0, z = 0;
  int64_t count() const { return x * y * z; }
  int64_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  bool operator==(const Dims3&) const = default;
};

// Upper bounds that every reader enforces before it allocates: 2^31 voxels is 4 GiB of int16,
// far above any clinical volume, and keeps every index product inside int64 with margin.
constexpr int64_t kMaxVolumeAxis = 65535;
constexpr int64_t kMaxVolumeVoxels = int64_t(1) << 31;
// The same limits as documented input ranges (docs/INPUT_RANGES.md): a raw sidecar's "dims" and
// "spacing_mm" are checked against them where the sidecar is read, every header's grid and
// voxel axes by validateDims and validateWorldFromVoxel.
inline constexpr InputRange kVolumeAxisVoxelsRange{1.0, double(kMaxVolumeAxis), "voxels",
                                                   "at most 2^31 voxels in all, 4 GiB of int16, refused before any "
                                                   "voxel is allocated",
                                                   true};
inline constexpr InputRange kVoxelSpacingMmRange{1e-6, 1e6, "mm",
                                                 "a nanometre to a kilometre: beyond either the file has the wrong "
                                                 "unit, and world and voxel coordinates stop being invertible"};

// Checks each axis is in kVolumeAxisVoxelsRange and the product within kMaxVolumeVoxels,
// computed without overflow. `what` names the source in the message.
Status validateDims(const Dims3& dims, const std::string& what);
// Checks that a worldFromVoxel is finite, affine and invertible, each voxel axis's length in
// kVoxelSpacingMmRange.
Status validateWorldFromVoxel(const Mat4& worldFromVoxel, const std::string& what);

struct ValueRange {
  double min = 0.0, max = 0.0;
};

class Volume {
 public:
  Volume() = default;

  // Allocates a zero-filled volume after validating dims, geometry and rescale.
  static Result<Volume> create(const Dims3& dims, VoxelType type, const Mat4& worldFromVoxel,
                               double rescaleSlope = 1.0, double rescaleIntercept = 0.0);
  // The same checks, then takes voxel bytes that already exist (read from a pipe, say) instead
  // of allocating: an error unless there are exactly dims.count() x the voxel size of them.
  static Result<Volume> adopt(const Dims3& dims, VoxelType type, const Mat4& worldFromVoxel, double rescaleSlope,
                              double rescaleIntercept, std::vector<uint8_t>&& bytes);
  // The checks of create and adopt on their own, for a reader that must refuse a description
  // before it reads the voxels: dims (validateDims), an invertible affine worldFromVoxel, and a
  // finite rescale with a non-zero slope.
  static Status validateDescription(const Dims3& dims, const Mat4& worldFromVoxel, double rescaleSlope,
                                    double rescaleIntercept);
  // Axis-aligned placement: voxel (0,0,0) at originMm, spacing along +x, +y, +z.
  static Mat4 axisAlignedWorldFromVoxel(const Vec3& spacingMm, const Vec3& originMm);

  const Dims3& dims() const { return dims_; }
  VoxelType type() const { return type_; }
  size_t voxelSize() const { return voxelTypeSize(type_); }
  int64_t voxelCount() const { return dims_.count(); }

  const Mat4& worldFromVoxel() const { return worldFromVoxel_; }
  const Mat4& voxelFromWorld() const { return voxelFromWorld_; }
  void setWorldFromVoxel(const Mat4& worldFromVoxel);
  // Length of each voxel axis in mm (the column norms of worldFromVoxel).
  Vec3 spacingMm() const;
  // World-space centre of the voxel grid (mid-point between the first and last voxel centres).
  Vec3 centerWorld() const;
  // Axis-aligned world bounds of the grid's outer faces (voxel centres +- half a voxel).
  void worldBounds(Vec3& minMm, Vec3& maxMm) const;

  double rescaleSlope() const { return rescaleSlope_; }
  double rescaleIntercept() const { return rescaleIntercept_; }

  std::vector<uint8_t>& bytes() { return bytes_; }
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  template <typename T> T* data() { return reinterpret_cast<T*>(bytes_.data()); }
  template <typename T> const T* data() const { return reinterpret_cast<const T*>(bytes_.data()); }

  int64_t index(int64_t i, int64_t j, int64_t k) const { return i + dims_.x * (j + dims_.y * k); }
  // Stored (native) value and physical value (slope * stored + intercept).
  double storedAt(int64_t linearIndex) const;
  double valueAt(int64_t i, int64_t j, int64_t k) const {
    return rescaleSlope_ * storedAt(index(i, j, k)) + rescaleIntercept_;
  }
  // Writes a stored value, rounded and clamped to the native type's range.
  void setStored(int64_t linearIndex, double stored);

  ValueRange storedRange() const;
  ValueRange valueRange() const;  // physical range (after rescale)
  bool hasNonFinite() const;      // only float volumes can hold NaN/inf

 private:
  // Builds the volume from a checked description and bytes of exactly the right size.
  static Volume assemble(const Dims3& dims, VoxelType type, const Mat4& worldFromVoxel, double rescaleSlope,
                         double rescaleIntercept, std::vector<uint8_t>&& bytes);
  Dims3 dims_;
  VoxelType type_ = VoxelType::UInt8;
  Mat4 worldFromVoxel_ = Mat4(1.0);
  Mat4 voxelFromWorld_ = Mat4(1.0);
  double rescaleSlope_ = 1.0;
  double rescaleIntercept_ = 0.0;
  std::vector<uint8_t> bytes_;
};

}  // namespace af

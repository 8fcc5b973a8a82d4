#include "core/volume.h"

#include <algorithm>
#include <limits>

namespace af {

size_t voxelTypeSize(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return 1;
    case VoxelType::Int16: return 2;
    case VoxelType::UInt16: return 2;
    case VoxelType::Float32: return 4;
  }
  return 1;
}

const char* voxelTypeName(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Float32: return "float32";
  }
  return "unknown";
}

Result<VoxelType> voxelTypeFromName(const std::string& name) {
  for (VoxelType t : {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32})
    if (name == voxelTypeName(t)) return t;
  if (name == "float") return VoxelType::Float32;
  return makeError(ErrorCode::Unsupported,
                   "unknown voxel type '" + name + "' (expected uint8, int16, uint16 or float32)");
}

Status validateDims(const Dims3& dims, const std::string& what) {
  int64_t product = 1;
  for (int a = 0; a < 3; ++a) {
    const int64_t n = dims[a];
    if (n < 1 || n > kMaxVolumeAxis)  // the value as an integer: a header's int64 may not fit a double
      return makeError(ErrorCode::InvalidFile, what + ": dimension " + std::to_string(a) + ": " +
                                                   outOfRangeProblem(std::to_string(n), kVolumeAxisVoxelsRange));
    product *= n;  // each factor <= 65535, so three factors stay below 2^48: no overflow
  }
  if (product > kMaxVolumeVoxels)
    return makeError(ErrorCode::InvalidFile, what + ": " + std::to_string(dims.x) + " x " +
                                                 std::to_string(dims.y) + " x " +
                                                 std::to_string(dims.z) + " voxels exceeds the " +
                                                 std::to_string(kMaxVolumeVoxels) + " limit");
  return {};
}

Status validateWorldFromVoxel(const Mat4& m, const std::string& what) {
  if (!allFinite(m)) return makeError(ErrorCode::InvalidFile, what + ": voxel-to-world matrix has NaN or inf");
  for (int a = 0; a < 3; ++a) {
    AF_TRY(checkRange(glm::length(Vec3(m[a])), kVoxelSpacingMmRange,
                      what + ": voxel spacing along axis " + std::to_string(a), ErrorCode::InvalidFile));
  }
  const double det = glm::determinant(Mat3(m));
  const Vec3 s(glm::length(Vec3(m[0])), glm::length(Vec3(m[1])), glm::length(Vec3(m[2])));
  if (std::abs(det) < 1e-6 * s.x * s.y * s.z)
    return makeError(ErrorCode::InvalidFile, what + ": voxel axes are degenerate (singular matrix)");
  if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0)
    return makeError(ErrorCode::InvalidFile, what + ": voxel-to-world matrix is not affine");
  return {};
}

Status Volume::validateDescription(const Dims3& dims, const Mat4& worldFromVoxel, double rescaleSlope,
                                  double rescaleIntercept) {
  AF_TRY(validateDims(dims, "volume"));
  AF_TRY(validateWorldFromVoxel(worldFromVoxel, "volume"));
  if (!std::isfinite(rescaleSlope) || !std::isfinite(rescaleIntercept) || rescaleSlope == 0.0)
    return makeError(ErrorCode::InvalidFile, "volume: rescale slope " + std::to_string(rescaleSlope) +
                                                 " / intercept " + std::to_string(rescaleIntercept) +
                                                 " is not a finite, non-zero scaling");
  return {};
}

Result<Volume> Volume::create(const Dims3& dims, VoxelType type, const Mat4& worldFromVoxel,
                              double rescaleSlope, double rescaleIntercept) {
  AF_TRY(validateDescription(dims, worldFromVoxel, rescaleSlope, rescaleIntercept));
  return assemble(dims, type, worldFromVoxel, rescaleSlope, rescaleIntercept,
                  std::vector<uint8_t>(size_t(dims.count()) * voxelTypeSize(type), 0));
}

Result<Volume> Volume::adopt(const Dims3& dims, VoxelType type, const Mat4& worldFromVoxel, double rescaleSlope,
                             double rescaleIntercept, std::vector<uint8_t>&& bytes) {
  AF_TRY(validateDescription(dims, worldFromVoxel, rescaleSlope, rescaleIntercept));
  if (bytes.size() != size_t(dims.count()) * voxelTypeSize(type))
    return makeError(ErrorCode::InvalidArgument, "volume: " + std::to_string(bytes.size()) + " voxel bytes for " +
                                                     std::to_string(dims.count()) + " voxels of " +
                                                     std::to_string(voxelTypeSize(type)) + " bytes");
  return assemble(dims, type, worldFromVoxel, rescaleSlope, rescaleIntercept, std::move(bytes));
}

Volume Volume::assemble(const Dims3& dims, VoxelType type, const Mat4& worldFromVoxel, double rescaleSlope,
                        double rescaleIntercept, std::vector<uint8_t>&& bytes) {
  Volume v;
  v.dims_ = dims;
  v.type_ = type;
  v.rescaleSlope_ = rescaleSlope;
  v.rescaleIntercept_ = rescaleIntercept;
  v.setWorldFromVoxel(worldFromVoxel);
  v.bytes_ = std::move(bytes);
  return v;
}

Mat4 Volume::axisAlignedWorldFromVoxel(const Vec3& spacingMm, const Vec3& originMm) {
  Mat4 m(1.0);
  m[0][0] = spacingMm.x;
  m[1][1] = spacingMm.y;
  m[2][2] = spacingMm.z;
  m[3] = Vec4(originMm, 1.0);
  return m;
}

void Volume::setWorldFromVoxel(const Mat4& worldFromVoxel) {
  worldFromVoxel_ = worldFromVoxel;
  voxelFromWorld_ = glm::inverse(worldFromVoxel);
}

Vec3 Volume::spacingMm() const {
  return {glm::length(Vec3(worldFromVoxel_[0])), glm::length(Vec3(worldFromVoxel_[1])),
          glm::length(Vec3(worldFromVoxel_[2]))};
}

Vec3 Volume::centerWorld() const {
  const Vec3 mid(0.5 * double(dims_.x - 1), 0.5 * double(dims_.y - 1), 0.5 * double(dims_.z - 1));
  return transformPoint(worldFromVoxel_, mid);
}

void Volume::worldBounds(Vec3& minMm, Vec3& maxMm) const {
  minMm = Vec3(std::numeric_limits<double>::infinity());
  maxMm = -minMm;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 v((corner & 1) ? double(dims_.x) - 0.5 : -0.5, (corner & 2) ? double(dims_.y) - 0.5 : -0.5,
                 (corner & 4) ? double(dims_.z) - 0.5 : -0.5);
    const Vec3 w = transformPoint(worldFromVoxel_, v);
    minMm = glm::min(minMm, w);
    maxMm = glm::max(maxMm, w);
  }
}

double Volume::storedAt(int64_t n) const {
  switch (type_) {
    case VoxelType::UInt8: return bytes_[size_t(n)];
    case VoxelType::Int16: { int16_t v; std::memcpy(&v, &bytes_[size_t(n) * 2], 2); return v; }
    case VoxelType::UInt16: { uint16_t v; std::memcpy(&v, &bytes_[size_t(n) * 2], 2); return v; }
    case VoxelType::Float32: { float v; std::memcpy(&v, &bytes_[size_t(n) * 4], 4); return v; }
  }
  return 0.0;
}

namespace {
template <typename T>
void storeClamped(uint8_t* dst, double v) {
  const double lo = double(std::numeric_limits<T>::lowest()), hi = double(std::numeric_limits<T>::max());
  const T t = T(std::clamp(std::nearbyint(v), lo, hi));
  std::memcpy(dst, &t, sizeof(T));
}
}  // namespace

void Volume::setStored(int64_t n, double v) {
  uint8_t* dst = &bytes_[size_t(n) * voxelSize()];
  switch (type_) {
    case VoxelType::UInt8: storeClamped<uint8_t>(dst, v); break;
    case VoxelType::Int16: storeClamped<int16_t>(dst, v); break;
    case VoxelType::UInt16: storeClamped<uint16_t>(dst, v); break;
    case VoxelType::Float32: { const float f = float(v); std::memcpy(dst, &f, 4); break; }
  }
}

namespace {
template <typename T>
ValueRange rangeOf(const T* p, int64_t n) {
  ValueRange r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
  bool any = false;
  for (int64_t i = 0; i < n; ++i) {
    const T v = p[i];
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) continue;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    any = true;
  }
  if (any) r = {double(lo), double(hi)};
  return r;
}
}  // namespace

ValueRange Volume::storedRange() const {
  const int64_t n = voxelCount();
  switch (type_) {
    case VoxelType::UInt8: return rangeOf(data<uint8_t>(), n);
    case VoxelType::Int16: return rangeOf(data<int16_t>(), n);
    case VoxelType::UInt16: return rangeOf(data<uint16_t>(), n);
    case VoxelType::Float32: return rangeOf(data<float>(), n);
  }
  return {};
}

ValueRange Volume::valueRange() const {
  const ValueRange s = storedRange();
  const double a = rescaleSlope_ * s.min + rescaleIntercept_, b = rescaleSlope_ * s.max + rescaleIntercept_;
  return {std::min(a, b), std::max(a, b)};
}

bool Volume::hasNonFinite() const {
  if (type_ != VoxelType::Float32) return false;
  const float* p = data<float>();
  for (int64_t i = 0, n = voxelCount(); i < n; ++i)
    if (!std::isfinite(p[i])) return true;
  return false;
}

}  // namespace af

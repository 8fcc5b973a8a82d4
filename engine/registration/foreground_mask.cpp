#include "registration/foreground_mask.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace af::registration {

namespace {

// Grows a 0/1 mask by r voxels along one axis (a running window count: O(n) per line).
void dilateAxis(std::vector<uint8_t>& m, const Dims3& d, int axis, int64_t r) {
  if (r <= 0) return;
  const int64_t n = d[axis];
  const int64_t stride = axis == 0 ? 1 : (axis == 1 ? d.x : d.x * d.y);
  const int64_t lines = d.count() / n;
  std::vector<uint8_t> line(static_cast<size_t>(n)), out(static_cast<size_t>(n));
  for (int64_t l = 0; l < lines; ++l) {
    // The first voxel of line l: the other two axes' index decomposed from l.
    int64_t base;
    if (axis == 0) base = l * d.x;
    else if (axis == 1) base = (l / d.x) * d.x * d.y + (l % d.x);
    else base = l;
    for (int64_t i = 0; i < n; ++i) line[size_t(i)] = m[size_t(base + i * stride)];
    int64_t count = 0;
    for (int64_t i = 0; i < std::min(n, r); ++i) count += line[size_t(i)];
    for (int64_t i = 0; i < n; ++i) {
      if (i + r < n) count += line[size_t(i + r)];
      if (i - r - 1 >= 0) count -= line[size_t(i - r - 1)];
      out[size_t(i)] = count > 0 ? 1 : 0;
    }
    for (int64_t i = 0; i < n; ++i) m[size_t(base + i * stride)] = out[size_t(i)];
  }
}

double valueAtLinear(const Volume& v, int64_t i) { return v.rescaleSlope() * v.storedAt(i) + v.rescaleIntercept(); }

Volume floatMask(const Volume& like, const std::vector<uint8_t>& bits) {
  Volume mask = Volume::create(like.dims(), VoxelType::Float32, like.worldFromVoxel()).value();
  float* p = mask.data<float>();
  for (size_t i = 0; i < bits.size(); ++i) p[i] = bits[i] ? 1.0f : 0.0f;
  return mask;
}

}  // namespace

int64_t maskVoxelCount(const Volume& mask) {
  int64_t n = 0;
  for (int64_t i = 0; i < mask.voxelCount(); ++i) n += mask.storedAt(i) != 0.0 ? 1 : 0;
  return n;
}

Volume automaticForegroundMask(const Volume& v, ForegroundMaskReport* report, double marginMm) {
  ForegroundMaskReport rep;
  rep.marginMm = marginMm;
  rep.maskFraction = 1.0;
  const int64_t n = v.voxelCount();
  const ValueRange range = v.valueRange();
  // Masked backgrounds are written as zero or as the volume's minimum: count both candidates.
  const double candidates[2] = {range.min, 0.0};
  int64_t best = -1;
  for (double c : candidates) {
    if (c < range.min || c > range.max) continue;
    int64_t k = 0;
    for (int64_t i = 0; i < n; ++i) k += valueAtLinear(v, i) == c ? 1 : 0;
    if (k > best) {
      best = k;
      rep.backgroundValue = c;
    }
  }
  rep.backgroundFraction = n > 0 ? double(std::max<int64_t>(best, 0)) / double(n) : 0.0;
  if (report) *report = rep;
  if (!(rep.backgroundFraction > kMostlyOneValueFraction) || !(range.max > range.min)) return Volume();

  const double tolerance = 0.01 * (range.max - range.min);
  std::vector<uint8_t> bits(static_cast<size_t>(n));
  int64_t foreground = 0;
  for (int64_t i = 0; i < n; ++i) {
    bits[size_t(i)] = std::abs(valueAtLinear(v, i) - rep.backgroundValue) > tolerance ? 1 : 0;
    foreground += bits[size_t(i)];
  }
  rep.foregroundFraction = double(foreground) / double(n);
  if (foreground == 0) {
    if (report) *report = rep;
    return Volume();
  }
  const Vec3 s = v.spacingMm();
  const double spacing[3] = {s.x, s.y, s.z};
  for (int axis = 0; axis < 3; ++axis) dilateAxis(bits, v.dims(), axis, int64_t(std::ceil(marginMm / spacing[axis] - 1e-9)));
  int64_t inMask = 0;
  for (uint8_t b : bits) inMask += b;
  rep.maskFraction = double(inMask) / double(n);
  rep.applied = true;
  if (report) *report = rep;
  return floatMask(v, bits);
}

Result<Volume> maskForImage(const Volume& mask, const Volume& image, const std::string& maskName,
                            const std::string& imageName) {
  const Dims3& a = mask.dims();
  const Dims3& b = image.dims();
  if (a.x != b.x || a.y != b.y || a.z != b.z) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "%s: the mask's grid is %lld x %lld x %lld but %s's is %lld x %lld x %lld",
                  maskName.c_str(), (long long)a.x, (long long)a.y, (long long)a.z, imageName.c_str(), (long long)b.x,
                  (long long)b.y, (long long)b.z);
    return makeError(ErrorCode::InvalidArgument, buf);
  }
  // Corners of the grid placed within 1e-4 mm: the same voxels in the same world places.
  const Dims3& d = a;
  double worst = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 voxel(c & 1 ? double(d.x - 1) : 0.0, c & 2 ? double(d.y - 1) : 0.0, c & 4 ? double(d.z - 1) : 0.0);
    worst = std::max(worst, glm::length(transformPoint(mask.worldFromVoxel(), voxel) -
                                        transformPoint(image.worldFromVoxel(), voxel)));
  }
  if (!(worst <= 1e-4)) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%s: the mask has %s's dimensions but not its placement (grid corners %.3g mm apart); resample "
                  "the mask onto the image's grid",
                  maskName.c_str(), imageName.c_str(), worst);
    return makeError(ErrorCode::InvalidArgument, buf);
  }
  std::vector<uint8_t> bits(static_cast<size_t>(mask.voxelCount()));
  int64_t count = 0;
  for (int64_t i = 0; i < mask.voxelCount(); ++i) {
    const double value = valueAtLinear(mask, i);
    bits[size_t(i)] = value != 0.0 && std::isfinite(value) ? 1 : 0;
    count += bits[size_t(i)];
  }
  if (count == 0)
    return makeError(ErrorCode::InvalidArgument, maskName + ": the mask is empty (every voxel is zero), so " +
                                                     imageName + " would not be sampled anywhere");
  return floatMask(image, bits);
}

}  // namespace af::registration

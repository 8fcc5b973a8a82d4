#include "registration/sample_lattice.h"

#include <algorithm>
#include <cmath>

#include "core/sampling.h"
#include "shared/registration.h"

namespace af::registration {

std::array<int64_t, 3> SampleLattice::fixedVoxel(int64_t i, int64_t j, int64_t k) const {
  const int64_t s = strideVoxels;
  std::array<int64_t, 3> v{i * s, j * s, k * s};
  if (s > 1) {
    const uint32_t linear = uint32_t((k * dims.y + j) * dims.x + i);
    const uint32_t h = gpu::registrationJitterHash(linear ^ jitterSeed);
    const uint32_t us = uint32_t(s);
    v[0] = std::min<int64_t>(v[0] + h % us, fixedDims.x - 1);
    v[1] = std::min<int64_t>(v[1] + (h / us) % us, fixedDims.y - 1);
    v[2] = std::min<int64_t>(v[2] + (h / (us * us)) % us, fixedDims.z - 1);
  }
  return v;
}

std::array<double, 3> SampleLattice::fixedPoint(int64_t i, int64_t j, int64_t k) const {
  const std::array<int64_t, 3> v = fixedVoxel(i, j, k);
  const uint32_t linear = uint32_t((k * dims.y + j) * dims.x + i);
  const std::array<float, 3> offset = gpu::registrationSubvoxelOffset(linear ^ jitterSeed);
  const int64_t last[3] = {fixedDims.x - 1, fixedDims.y - 1, fixedDims.z - 1};
  std::array<double, 3> p{};
  for (int r = 0; r < 3; ++r) p[size_t(r)] = std::clamp(double(v[size_t(r)]) + double(offset[size_t(r)]), 0.0, double(last[r]));
  return p;
}

SampleLattice makeSampleLattice(const Dims3& fixedDims, int64_t maxSamples, uint32_t jitterSeed) {
  SampleLattice l;
  l.fixedDims = fixedDims;
  l.jitterSeed = jitterSeed;
  // s^3 must stay below 2^32 / s for the hash split; 32 is far beyond any useful stride.
  for (int s = 1; s <= 32; ++s) {
    l.strideVoxels = s;
    l.dims = {(fixedDims.x + s - 1) / s, (fixedDims.y + s - 1) / s, (fixedDims.z + s - 1) / s};
    if (maxSamples <= 0 || l.count() <= maxSamples) break;
  }
  return l;
}

namespace {
// Whether lattice point (i, j, k) is sampled: its nearest fixed voxel is in the mask.
bool inMask(const SampleLattice& l, const Volume& mask, int64_t i, int64_t j, int64_t k) {
  const auto p = l.fixedPoint(i, j, k);
  return mask.storedAt(mask.index(int64_t(std::lround(p[0])), int64_t(std::lround(p[1])), int64_t(std::lround(p[2])))) >
         0.0;
}

int64_t maskedCount(const SampleLattice& l, const Volume& mask) {
  int64_t n = 0;
  for (int64_t k = 0; k < l.dims.z; ++k)
    for (int64_t j = 0; j < l.dims.y; ++j)
      for (int64_t i = 0; i < l.dims.x; ++i) n += inMask(l, mask, i, j, k) ? 1 : 0;
  return n;
}
}  // namespace

Result<std::shared_ptr<const MetricLevel>> makeMetricLevel(Volume fixed, Volume moving, HistogramSpec spec,
                                                           int64_t maxSamples, uint32_t jitterSeed,
                                                           const Volume* fixedMask) {
  if (fixed.hasNonFinite())
    return makeError(ErrorCode::NumericalFailure, "the fixed volume holds NaN or inf voxels");
  if (moving.hasNonFinite())
    return makeError(ErrorCode::NumericalFailure, "the moving volume holds NaN or inf voxels");
  if (fixedMask) {
    const Dims3& md = fixedMask->dims();
    if (md.x != fixed.dims().x || md.y != fixed.dims().y || md.z != fixed.dims().z)
      return makeError(ErrorCode::InvalidArgument, "the sampling mask is not on the fixed volume's grid");
    if (spec.bins > int(kMaskedOutBin))
      return makeError(ErrorCode::InvalidArgument, "a masked registration allows at most 255 histogram bins");
  }
  auto level = std::make_shared<MetricLevel>();
  level->lattice = makeSampleLattice(fixed.dims(), maxSamples, jitterSeed);
  if (fixedMask) {
    // The stride that keeps the sampled points (not all lattice points) within maxSamples.
    for (int s = 1; s <= 32; ++s) {
      SampleLattice l = makeSampleLattice(fixed.dims(), 0, jitterSeed);
      l.strideVoxels = s;
      l.dims = {(fixed.dims().x + s - 1) / s, (fixed.dims().y + s - 1) / s, (fixed.dims().z + s - 1) / s};
      level->lattice = l;
      if (maxSamples <= 0 || maskedCount(l, *fixedMask) <= maxSamples) break;
    }
    level->masked = true;
  }
  if (level->lattice.count() >= (int64_t(1) << 32))
    return makeError(ErrorCode::InvalidArgument, "too many lattice points for 32-bit sample indices");
  spec.weightOne = weightOneForSamples(level->lattice.count());
  if (spec.weightOne == 0)
    return makeError(ErrorCode::InvalidArgument, "too many samples per evaluation for the histogram counts");
  AF_TRY(validateHistogramSpec(spec));
  const SampleLattice& l = level->lattice;
  level->fixedBins.resize(size_t(l.count()));
  level->fixedBinTotals.assign(size_t(spec.bins), 0);
  for (int64_t k = 0; k < l.dims.z; ++k)
    for (int64_t j = 0; j < l.dims.y; ++j)
      for (int64_t i = 0; i < l.dims.x; ++i) {
        uint8_t& bin = level->fixedBins[size_t((k * l.dims.y + j) * l.dims.x + i)];
        if (fixedMask && !inMask(l, *fixedMask, i, j, k)) {
          bin = kMaskedOutBin;
          continue;
        }
        if (fixedMask) level->sampledPoints.push_back(uint32_t((k * l.dims.y + j) * l.dims.x + i));
        const auto p = l.fixedPoint(i, j, k);
        bin = uint8_t(fixedBinOf(sampleTrilinear(fixed, Vec3(p[0], p[1], p[2])), spec.fixedRange, spec.bins));
        level->fixedBinTotals[bin]++;
        level->sampleCount++;
      }
  if (level->sampleCount == 0)
    return makeError(ErrorCode::InvalidArgument, "the sampling mask leaves no sample on the fixed grid");
  level->fixed = std::move(fixed);
  level->moving = std::move(moving);
  level->spec = spec;
  return std::shared_ptr<const MetricLevel>(std::move(level));
}

Mat4 movingTextureFromFixedVoxel(const MetricLevel& level, const Mat4& movingFromFixed) {
  const Dims3& d = level.moving.dims();
  Mat4 textureFromVoxel(1.0);
  textureFromVoxel[0][0] = 1.0 / double(d.x);
  textureFromVoxel[1][1] = 1.0 / double(d.y);
  textureFromVoxel[2][2] = 1.0 / double(d.z);
  textureFromVoxel[3] = Vec4(0.5 / double(d.x), 0.5 / double(d.y), 0.5 / double(d.z), 1.0);
  return textureFromVoxel * level.moving.voxelFromWorld() * movingFromFixed * level.fixed.worldFromVoxel();
}

}  // namespace af::registration

#include "segmentation/half_maximum.h"

#include <algorithm>
#include <cmath>

#include "segmentation/parallel.h"

namespace af::seg {

double LocalBackground::at(double i, double j, double k) const {
  const double b = double(blockVoxels);
  // Block c covers voxels [c b, (c + 1) b - 1]; its centre is at c b + (b - 1) / 2.
  auto axis = [&](double x, int64_t n, int64_t& c0, double& w) {
    const double u = std::clamp((x - 0.5 * (b - 1.0)) / b, 0.0, double(n - 1));
    c0 = std::min<int64_t>(int64_t(u), std::max<int64_t>(0, n - 2));
    w = n > 1 ? u - double(c0) : 0.0;
  };
  int64_t x0, y0, z0;
  double wx, wy, wz;
  axis(i, blocks.x, x0, wx);
  axis(j, blocks.y, y0, wy);
  axis(k, blocks.z, z0, wz);
  auto v = [&](int64_t x, int64_t y, int64_t z) {
    x = std::min(x, blocks.x - 1), y = std::min(y, blocks.y - 1), z = std::min(z, blocks.z - 1);
    return double(values[size_t(x + blocks.x * (y + blocks.y * z))]);
  };
  const double c00 = v(x0, y0, z0) * (1 - wx) + v(x0 + 1, y0, z0) * wx;
  const double c10 = v(x0, y0 + 1, z0) * (1 - wx) + v(x0 + 1, y0 + 1, z0) * wx;
  const double c01 = v(x0, y0, z0 + 1) * (1 - wx) + v(x0 + 1, y0, z0 + 1) * wx;
  const double c11 = v(x0, y0 + 1, z0 + 1) * (1 - wx) + v(x0 + 1, y0 + 1, z0 + 1) * wx;
  return (c00 * (1 - wy) + c10 * wy) * (1 - wz) + (c01 * (1 - wy) + c11 * wy) * wz;
}

namespace {

// The median of a block's voxels below `lower`, over every other voxel along each axis (an
// eighth of them: a median of hundreds of samples is as good as of thousands, for an eighth of
// the time).
template <typename T>
void blockMedian(const Volume& volume, LocalBackground& bg, int64_t blk, double lower, double minValidFraction,
                 std::vector<float>& samples, std::vector<uint8_t>& valid) {
  const Dims3& d = volume.dims();
  const int64_t b = bg.blockVoxels;
  const T* in = volume.data<T>();
  const double slope = volume.rescaleSlope(), intercept = volume.rescaleIntercept();
  const int64_t bx = blk % bg.blocks.x, by = blk / bg.blocks.x % bg.blocks.y, bz = blk / (bg.blocks.x * bg.blocks.y);
  samples.clear();
  int64_t total = 0;
  for (int64_t k = bz * b; k < std::min(d.z, (bz + 1) * b); k += 2)
    for (int64_t j = by * b; j < std::min(d.y, (by + 1) * b); j += 2) {
      const T* row = in + d.x * (j + d.y * k);
      for (int64_t i = bx * b; i < std::min(d.x, (bx + 1) * b); i += 2) {
        const double v = slope * double(row[i]) + intercept;
        ++total;
        if (v < lower) samples.push_back(float(v));
      }
    }
  if (samples.empty() || double(samples.size()) < minValidFraction * double(total)) return;
  auto mid = samples.begin() + ptrdiff_t(samples.size() / 2);
  std::nth_element(samples.begin(), mid, samples.end());
  bg.values[size_t(blk)] = *mid;
  valid[size_t(blk)] = 1;
}

}  // namespace

Result<LocalBackground> estimateLocalBackground(const Volume& volume, double lower, double globalBackground,
                                                const HalfMaximumOptions& o) {
  if (volume.voxelCount() <= 0) return makeError(ErrorCode::InvalidArgument, "local background: the volume is empty");
  if (o.blockVoxels < 2 || !(o.minValidFraction > 0.0 && o.minValidFraction <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "local background: block size must be >= 2 voxels and the valid fraction in (0, 1]");
  if (!std::isfinite(lower) || !std::isfinite(globalBackground))
    return makeError(ErrorCode::InvalidArgument, "local background: the threshold and background must be finite");
  const Dims3& d = volume.dims();
  const int64_t b = o.blockVoxels;
  LocalBackground bg;
  bg.blockVoxels = o.blockVoxels;
  bg.blocks = Dims3{(d.x + b - 1) / b, (d.y + b - 1) / b, (d.z + b - 1) / b};
  const int64_t nBlocks = bg.blocks.count();
  bg.values.assign(size_t(nBlocks), 0.0f);
  std::vector<uint8_t> valid(size_t(nBlocks), 0);
  parallelChunks(nBlocks, 1, resolveThreads(o.threads), [&](int64_t begin, int64_t end) {
    std::vector<float> samples;
    for (int64_t blk = begin; blk < end; ++blk) {
      switch (volume.type()) {
        case VoxelType::UInt8: blockMedian<uint8_t>(volume, bg, blk, lower, o.minValidFraction, samples, valid); break;
        case VoxelType::Int16: blockMedian<int16_t>(volume, bg, blk, lower, o.minValidFraction, samples, valid); break;
        case VoxelType::UInt16: blockMedian<uint16_t>(volume, bg, blk, lower, o.minValidFraction, samples, valid); break;
        case VoxelType::Float32: blockMedian<float>(volume, bg, blk, lower, o.minValidFraction, samples, valid); break;
      }
    }
  });
  // Blocks inside large vessels: the mean of valid face neighbours, grown outwards in rounds so
  // the result does not depend on the visiting order.
  for (int round = 0; round < 64; ++round) {
    std::vector<uint8_t> next = valid;
    std::vector<float> values = bg.values;
    bool changed = false, missing = false;
    for (int64_t blk = 0; blk < nBlocks; ++blk) {
      if (valid[size_t(blk)]) continue;
      const int64_t bx = blk % bg.blocks.x, by = blk / bg.blocks.x % bg.blocks.y, bz = blk / (bg.blocks.x * bg.blocks.y);
      double sum = 0.0;
      int count = 0;
      const int64_t nb[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
      for (const auto& n : nb) {
        const int64_t x = bx + n[0], y = by + n[1], z = bz + n[2];
        if (x < 0 || y < 0 || z < 0 || x >= bg.blocks.x || y >= bg.blocks.y || z >= bg.blocks.z) continue;
        const size_t other = size_t(x + bg.blocks.x * (y + bg.blocks.y * z));
        if (valid[other]) sum += bg.values[other], ++count;
      }
      if (count > 0) {
        values[size_t(blk)] = float(sum / count);
        next[size_t(blk)] = 1;
        changed = true;
      } else {
        missing = true;
      }
    }
    valid.swap(next);
    bg.values.swap(values);
    if (!missing || !changed) break;
  }
  for (int64_t blk = 0; blk < nBlocks; ++blk)
    if (!valid[size_t(blk)]) bg.values[size_t(blk)] = float(globalBackground);
  return bg;
}

namespace {

// One row of the field: the block values interpolated in y and z once per row, then in x per
// voxel with weights shared by every row.
template <typename T>
void fieldRows(const Volume& volume, const LocalBackground& bg, double lumenValue, float* out, int64_t begin, int64_t end) {
  const Dims3& d = volume.dims();
  const T* in = volume.data<T>();
  const double slope = volume.rescaleSlope(), intercept = volume.rescaleIntercept();
  const double b = double(bg.blockVoxels);
  auto axis = [&](double x, int64_t n, int64_t& c0, double& w) {
    const double u = std::clamp((x - 0.5 * (b - 1.0)) / b, 0.0, double(n - 1));
    c0 = std::min<int64_t>(int64_t(u), std::max<int64_t>(0, n - 2));
    w = n > 1 ? u - double(c0) : 0.0;
  };
  std::vector<int64_t> x0(size_t(d.x));
  std::vector<double> wx(size_t(d.x));
  for (int64_t i = 0; i < d.x; ++i) axis(double(i), bg.blocks.x, x0[size_t(i)], wx[size_t(i)]);
  std::vector<double> line(size_t(bg.blocks.x + 1));
  const double floorContrast = 1e-6 * (std::abs(lumenValue) + 1.0);
  for (int64_t row = begin; row < end; ++row) {
    const int64_t j = row % d.y, k = row / d.y;
    int64_t y0, z0;
    double wy, wz;
    axis(double(j), bg.blocks.y, y0, wy);
    axis(double(k), bg.blocks.z, z0, wz);
    const int64_t y1 = std::min(y0 + 1, bg.blocks.y - 1), z1 = std::min(z0 + 1, bg.blocks.z - 1);
    for (int64_t x = 0; x < bg.blocks.x; ++x) {
      auto v = [&](int64_t y, int64_t z) { return double(bg.values[size_t(x + bg.blocks.x * (y + bg.blocks.y * z))]); };
      line[size_t(x)] = (v(y0, z0) * (1 - wy) + v(y1, z0) * wy) * (1 - wz) + (v(y0, z1) * (1 - wy) + v(y1, z1) * wy) * wz;
    }
    line[size_t(bg.blocks.x)] = line[size_t(bg.blocks.x - 1)];
    const int64_t base = d.x * row;
    for (int64_t i = 0; i < d.x; ++i) {
      const size_t c = size_t(x0[size_t(i)]);
      const double back = line[c] + wx[size_t(i)] * (line[c + 1] - line[c]);
      // Where the local background reaches the lumen (a bright artefact block) the contrast is
      // clamped so that the field stays finite; such voxels read as background.
      const double contrast = std::max(lumenValue - back, floorContrast);
      out[base + i] = float((slope * double(in[base + i]) + intercept - back) / contrast);
    }
  }
}

}  // namespace

Result<Volume> halfMaximumField(const Volume& volume, const LocalBackground& background, double lumenValue, int threads) {
  if (volume.voxelCount() <= 0 || volume.bytes().size() != size_t(volume.voxelCount()) * volume.voxelSize())
    return makeError(ErrorCode::InvalidArgument, "half-maximum field: the volume is empty");
  if (!std::isfinite(lumenValue)) return makeError(ErrorCode::InvalidArgument, "half-maximum field: the lumen value is not finite");
  if (background.values.size() != size_t(background.blocks.count()) || background.values.empty())
    return makeError(ErrorCode::InvalidArgument, "half-maximum field: the local background does not match its block grid");
  AF_ASSIGN(Volume field, Volume::create(volume.dims(), VoxelType::Float32, volume.worldFromVoxel()));
  const Dims3& d = volume.dims();
  float* out = field.data<float>();
  parallelChunks(d.z * d.y, 16, resolveThreads(threads), [&](int64_t begin, int64_t end) {
    switch (volume.type()) {
      case VoxelType::UInt8: fieldRows<uint8_t>(volume, background, lumenValue, out, begin, end); break;
      case VoxelType::Int16: fieldRows<int16_t>(volume, background, lumenValue, out, begin, end); break;
      case VoxelType::UInt16: fieldRows<uint16_t>(volume, background, lumenValue, out, begin, end); break;
      case VoxelType::Float32: fieldRows<float>(volume, background, lumenValue, out, begin, end); break;
    }
  });
  return field;
}

Result<Volume> dilateLabels(const Volume& labels, int threads) {
  if (labels.type() != VoxelType::UInt8 || labels.voxelCount() <= 0 || labels.bytes().size() != size_t(labels.voxelCount()))
    return makeError(ErrorCode::InvalidArgument, "dilating labels: a non-empty uint8 label volume is needed");
  const Dims3& d = labels.dims();
  AF_ASSIGN(Volume out, Volume::create(d, VoxelType::UInt8, labels.worldFromVoxel()));
  const uint8_t* in = labels.data<uint8_t>();
  uint8_t* o = out.data<uint8_t>();
  // Per output row: the OR of the 3 x 3 input rows around it (contiguous, so whole words at a
  // time), then the OR along the row. Labels are 0 or 1 (any non-zero reads as 1).
  // Vessels are sparse: rows without a label are skipped (the output starts all zero).
  std::vector<uint8_t> rowUsed(size_t(d.y * d.z), 0);
  parallelChunks(d.y * d.z, 256, resolveThreads(threads), [&](int64_t begin, int64_t end) {
    for (int64_t row = begin; row < end; ++row) {
      const uint8_t* src = in + d.x * row;
      rowUsed[size_t(row)] = std::any_of(src, src + d.x, [](uint8_t v) { return v != 0; });
    }
  });
  parallelChunks(d.y * d.z, 64, resolveThreads(threads), [&](int64_t begin, int64_t end) {
    std::vector<uint8_t> acc(size_t(d.x));
    for (int64_t row = begin; row < end; ++row) {
      const int64_t j = row % d.y, k = row / d.y;
      bool any = false;
      for (int64_t z = std::max<int64_t>(0, k - 1); z <= std::min(d.z - 1, k + 1); ++z)
        for (int64_t y = std::max<int64_t>(0, j - 1); y <= std::min(d.y - 1, j + 1); ++y) {
          if (!rowUsed[size_t(y + d.y * z)]) continue;
          if (!any) std::fill(acc.begin(), acc.end(), uint8_t(0));
          any = true;
          const uint8_t* src = in + d.x * (y + d.y * z);
          for (int64_t i = 0; i < d.x; ++i) acc[size_t(i)] |= src[i];
        }
      if (!any) continue;
      uint8_t* dst = o + d.x * row;
      for (int64_t i = 0; i < d.x; ++i) {
        const uint8_t v = acc[size_t(i)] | (i > 0 ? acc[size_t(i - 1)] : 0) | (i + 1 < d.x ? acc[size_t(i + 1)] : 0);
        dst[i] = v ? 1 : 0;
      }
    }
  });
  return out;
}

bool backgroundIsUniform(const LocalBackground& background, double value, double tolerance) {
  for (float b : background.values)
    if (!(std::abs(double(b) - value) <= tolerance)) return false;
  return true;
}

Result<Volume> uniformHalfMaximumField(const Volume& volume, double background, double lumenValue) {
  const double contrast = lumenValue - background;
  if (!std::isfinite(contrast) || !(contrast > 0.0))
    return makeError(ErrorCode::InvalidArgument, "half-maximum field: the lumen value must lie above the background");
  std::vector<uint8_t> bytes = volume.bytes();
  return Volume::adopt(volume.dims(), volume.type(), volume.worldFromVoxel(), volume.rescaleSlope() / contrast,
                       (volume.rescaleIntercept() - background) / contrast, std::move(bytes));
}

}  // namespace af::seg

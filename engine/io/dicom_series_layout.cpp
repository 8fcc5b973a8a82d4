#include "io/dicom_series_layout.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/file_util.h"

namespace af::io {

Error seriesError(const std::string& folder, const std::string& problem) {
  return makeError(ErrorCode::InvalidFile, "'" + folder + "': " + problem);
}

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

namespace {

// Checks that every slice agrees with the first on what makes them one grid.
Status checkConsistent(const std::string& folder, const std::vector<SliceHeader>& slices) {
  const SliceHeader& a = slices.front();
  auto differs = [](double x, double y) { return std::abs(x - y) > 1e-4 * std::max(1.0, std::abs(x)); };
  for (const SliceHeader& b : slices) {
    auto mismatch = [&](const std::string& what, const std::string& va, const std::string& vb) {
      return seriesError(folder, what + " differs between slices: " + va + " in '" + fileName(a.path) + "', " + vb +
                                     " in '" + fileName(b.path) + "'");
    };
    if (a.rows != b.rows || a.columns != b.columns)
      return mismatch("Rows x Columns", std::to_string(a.rows) + " x " + std::to_string(a.columns),
                      std::to_string(b.rows) + " x " + std::to_string(b.columns));
    if (differs(a.rowSpacingMm, b.rowSpacingMm) || differs(a.columnSpacingMm, b.columnSpacingMm))
      return mismatch("PixelSpacing", formatNumber(a.rowSpacingMm) + "\\" + formatNumber(a.columnSpacingMm),
                      formatNumber(b.rowSpacingMm) + "\\" + formatNumber(b.columnSpacingMm));
    for (int c = 0; c < 3; ++c)
      if (differs(a.rowDirection[c], b.rowDirection[c]) || differs(a.columnDirection[c], b.columnDirection[c]))
        return mismatch("ImageOrientationPatient", "one orientation", "another");
    if (a.bitsAllocated != b.bitsAllocated)
      return mismatch("BitsAllocated", std::to_string(a.bitsAllocated), std::to_string(b.bitsAllocated));
    if (a.pixelRepresentation != b.pixelRepresentation)
      return mismatch("PixelRepresentation", std::to_string(a.pixelRepresentation), std::to_string(b.pixelRepresentation));
  }
  return {};
}

// Sorts along the normal and returns the mean step vector (LPS mm) between slice positions.
Result<Vec3> sortAndMeasure(const std::string& folder, std::vector<SliceHeader>& slices) {
  const Vec3 normal = glm::normalize(glm::cross(slices[0].rowDirection, slices[0].columnDirection));
  for (SliceHeader& s : slices) s.alongNormalMm = glm::dot(s.positionLps, normal);
  std::sort(slices.begin(), slices.end(),
            [](const SliceHeader& x, const SliceHeader& y) { return x.alongNormalMm < y.alongNormalMm; });
  const size_t n = slices.size();
  if (n == 1) {
    const SliceHeader& s = slices[0];
    const double step = s.spacingBetweenSlicesMm > 0 ? s.spacingBetweenSlicesMm
                                                     : (s.sliceThicknessMm > 0 ? s.sliceThicknessMm : 1.0);
    return normal * step;
  }
  std::vector<double> gaps;
  for (size_t k = 1; k < n; ++k) gaps.push_back(slices[k].alongNormalMm - slices[k - 1].alongNormalMm);
  for (size_t k = 1; k < n; ++k)
    if (gaps[k - 1] < 1e-3)
      return seriesError(folder, "two slices at the same position " + formatNumber(slices[k].alongNormalMm) +
                                     " mm along the normal: '" + fileName(slices[k - 1].path) + "' and '" +
                                     fileName(slices[k].path) + "' (duplicate or a second acquisition)");
  std::vector<double> sorted = gaps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double expected = sorted[sorted.size() / 2];  // median: robust to the one odd gap
  const double tolerance = std::max(0.01, 0.01 * expected);
  for (size_t k = 1; k < n; ++k)
    if (std::abs(gaps[k - 1] - expected) > tolerance)
      return seriesError(folder, "slice spacing is not uniform: " + formatNumber(gaps[k - 1]) + " mm between positions " +
                                     formatNumber(slices[k - 1].alongNormalMm) + " ('" + fileName(slices[k - 1].path) +
                                     "') and " + formatNumber(slices[k].alongNormalMm) + " ('" +
                                     fileName(slices[k].path) + "') where the others are " + formatNumber(expected) +
                                     " mm" + (gaps[k - 1] > expected ? " (missing slice?)" : ""));
  const Vec3 step = (slices[n - 1].positionLps - slices[0].positionLps) / double(n - 1);
  // Every position must sit on the line first + k * step, or the stack is not one affine grid.
  for (size_t k = 0; k < n; ++k) {
    const double off = glm::length(slices[k].positionLps - (slices[0].positionLps + double(k) * step));
    if (off > tolerance)
      return seriesError(folder, "slice '" + fileName(slices[k].path) + "' is " + formatNumber(off) +
                                     " mm off the line through the other slice positions");
  }
  return step;
}

}  // namespace

Result<SeriesLayout> planSeriesLayout(const std::string& folder, std::vector<SliceHeader>& slices) {
  if (slices.empty()) return seriesError(folder, "no slices");
  AF_TRY(checkConsistent(folder, slices));
  AF_ASSIGN(const Vec3 stepLps, sortAndMeasure(folder, slices));
  const SliceHeader& first = slices.front();
  Mat4 lps(1.0);
  lps[0] = Vec4(first.rowDirection * first.columnSpacingMm, 0.0);
  lps[1] = Vec4(first.columnDirection * first.rowSpacingMm, 0.0);
  lps[2] = Vec4(stepLps, 0.0);
  lps[3] = Vec4(first.positionLps, 1.0);
  Mat4 rasFromLps(1.0);
  rasFromLps[0][0] = -1.0;
  rasFromLps[1][1] = -1.0;

  SeriesLayout layout;
  layout.worldFromVoxel = rasFromLps * lps;
  bool sameRescale = true;
  for (const SliceHeader& s : slices)
    sameRescale = sameRescale && s.rescaleSlope == first.rescaleSlope && s.rescaleIntercept == first.rescaleIntercept;
  layout.rescaleDiffers = !sameRescale;
  layout.widen8 = first.bitsAllocated == 8 && first.pixelRepresentation == 1;
  layout.type = first.bitsAllocated == 8 ? (layout.widen8 ? VoxelType::Int16 : VoxelType::UInt8)
                                         : (first.pixelRepresentation ? VoxelType::Int16 : VoxelType::UInt16);
  if (!sameRescale) layout.type = VoxelType::Float32;
  layout.rescaleSlope = sameRescale ? first.rescaleSlope : 1.0;
  layout.rescaleIntercept = sameRescale ? first.rescaleIntercept : 0.0;
  layout.dims = Dims3{first.columns, first.rows, int64_t(slices.size())};
  AF_TRY(validateDims(layout.dims, "'" + folder + "'"));
  return layout;
}

}  // namespace af::io

#include "io/dicom_series.h"

#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/log.h"
#include "io/dicom_slice_header.h"
#include "io/file_util.h"

namespace af::io {

namespace fs = std::filesystem;

namespace {

Error seriesError(const std::string& folder, const std::string& problem) {
  return makeError(ErrorCode::InvalidFile, "'" + folder + "': " + problem);
}

std::string fileName(const std::string& path) { return fs::path(path).filename().string(); }

// Candidate files: regular, not hidden (".DS_Store", editor backups), sorted for stable messages.
Result<std::vector<std::string>> listFiles(const std::string& folder) {
  if (!isDirectory(folder)) return makeError(ErrorCode::IoError, "'" + folder + "' is not a folder");
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code fileEc;
    if (entry.is_regular_file(fileEc)) files.push_back(entry.path().string());
  }
  if (ec) return makeError(ErrorCode::IoError, "cannot list '" + folder + "': " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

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

// Copies one decoded slice into the volume (k-th slice), converting when asked.
void storeSlice(const std::vector<char>& pixels, const SliceHeader& s, bool toPhysicalFloat, bool widen8,
                Volume& volume, int64_t k) {
  const size_t count = size_t(s.rows) * size_t(s.columns);
  const int64_t base = k * int64_t(count);
  if (!toPhysicalFloat && !widen8) {
    std::memcpy(volume.bytes().data() + size_t(base) * volume.voxelSize(), pixels.data(), count * volume.voxelSize());
    return;
  }
  for (size_t p = 0; p < count; ++p) {
    double stored = 0.0;
    if (s.bitsAllocated == 8) {
      stored = s.pixelRepresentation ? double(int8_t(pixels[p])) : double(uint8_t(pixels[p]));
    } else if (s.pixelRepresentation) {
      int16_t v; std::memcpy(&v, &pixels[p * 2], 2); stored = v;
    } else {
      uint16_t v; std::memcpy(&v, &pixels[p * 2], 2); stored = v;
    }
    volume.setStored(base + int64_t(p), toPhysicalFloat ? s.rescaleSlope * stored + s.rescaleIntercept : stored);
  }
}

Result<std::vector<char>> readSlicePixels(const SliceHeader& s) {
  const uint64_t expected = uint64_t(s.rows) * uint64_t(s.columns) * uint64_t(s.bitsAllocated / 8);
  gdcm::ImageReader reader;
  reader.SetFileName(s.path.c_str());
  if (!reader.Read())
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': GDCM cannot read the pixel data (truncated or corrupt file)");
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const gdcm::Tag pixelTag(0x7fe0, 0x0010);
  if (!ds.FindDataElement(pixelTag))
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': no Pixel Data element");
  const gdcm::DataElement& pixelData = ds.GetDataElement(pixelTag);
  if (const gdcm::ByteValue* bv = pixelData.GetByteValue()) {
    // Uncompressed: the element's real length must cover what Rows x Columns claim.
    if (uint64_t(bv->GetLength()) < expected)
      return makeError(ErrorCode::InvalidFile, "'" + s.path + "': pixel data has " + std::to_string(bv->GetLength()) +
                                                   " bytes but " + std::to_string(s.rows) + " x " + std::to_string(s.columns) +
                                                   " x " + std::to_string(s.bitsAllocated / 8) + " = " +
                                                   std::to_string(expected) + " are needed (truncated file?)");
  }
  const gdcm::Image& image = reader.GetImage();
  if (uint64_t(image.GetBufferLength()) != expected)
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': decoded pixel buffer has " +
                                                 std::to_string(image.GetBufferLength()) + " bytes, expected " +
                                                 std::to_string(expected));
  std::vector<char> pixels(static_cast<size_t>(expected));
  if (!image.GetBuffer(pixels.data()))
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': GDCM cannot decode the pixel data (truncated or corrupt)");
  return pixels;
}

Result<Volume> assemble(const std::string& folder, std::vector<SliceHeader> slices) {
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
  const Mat4 worldFromVoxel = rasFromLps * lps;

  bool sameRescale = true;
  for (const SliceHeader& s : slices)
    sameRescale = sameRescale && s.rescaleSlope == first.rescaleSlope && s.rescaleIntercept == first.rescaleIntercept;
  const bool widen8 = first.bitsAllocated == 8 && first.pixelRepresentation == 1;
  VoxelType type = first.bitsAllocated == 8 ? (widen8 ? VoxelType::Int16 : VoxelType::UInt8)
                                            : (first.pixelRepresentation ? VoxelType::Int16 : VoxelType::UInt16);
  if (!sameRescale) {
    logInfo("'" + folder + "': rescale slope/intercept differ between slices; converting to float32 physical values");
    type = VoxelType::Float32;
  }
  const Dims3 dims{first.columns, first.rows, int64_t(slices.size())};
  AF_TRY(validateDims(dims, "'" + folder + "'"));
  auto created = Volume::create(dims, type, worldFromVoxel, sameRescale ? first.rescaleSlope : 1.0,
                                sameRescale ? first.rescaleIntercept : 0.0);
  if (!created.ok()) return created.error().withContext("'" + folder + "'");
  Volume volume = std::move(created).value();
  for (size_t k = 0; k < slices.size(); ++k) {
    AF_ASSIGN(const std::vector<char> pixels, readSlicePixels(slices[k]));
    storeSlice(pixels, slices[k], !sameRescale, widen8, volume, int64_t(k));
  }
  return volume;
}

Result<Volume> readSeriesUnchecked(const std::string& folder, const std::string& seriesUid) {
  AF_ASSIGN(const std::vector<std::string> files, listFiles(folder));
  std::map<std::string, std::vector<SliceHeader>> bySeries;
  std::vector<std::string> skipped;
  for (const std::string& path : files) {
    std::string whyNot;
    AF_ASSIGN(auto header, readSliceHeader(path, whyNot));
    if (!header) {
      logInfo("DICOM series '" + folder + "': skipping '" + fileName(path) + "': " + whyNot);
      skipped.push_back(fileName(path) + " (" + whyNot + ")");
      continue;
    }
    bySeries[header->seriesUid].push_back(*header);
  }
  if (bySeries.empty()) {
    std::string detail = files.empty() ? "the folder holds no files" : std::to_string(files.size()) + " files skipped: ";
    for (size_t i = 0; i < skipped.size() && i < 5; ++i) detail += (i ? ", " : "") + skipped[i];
    if (skipped.size() > 5) detail += ", ...";
    return seriesError(folder, "no DICOM image files (" + detail + ")");
  }
  if (!seriesUid.empty()) {
    auto it = bySeries.find(seriesUid);
    if (it == bySeries.end()) return seriesError(folder, "no slices of series " + seriesUid);
    return assemble(folder, std::move(it->second));
  }
  if (bySeries.size() > 1) {
    std::string list;
    for (const auto& [uid, slices] : bySeries)
      list += (list.empty() ? "" : ", ") + uid + " (" + std::to_string(slices.size()) + " files)";
    return seriesError(folder, std::to_string(bySeries.size()) + " DICOM series in one folder: " + list +
                                   "; select one by SeriesInstanceUID or give one of its files");
  }
  return assemble(folder, std::move(bySeries.begin()->second));
}

// GDCM reports parse problems on stderr and can throw from deep inside its parsers; both are
// turned into Result errors here. Its tracing is global, so it stays quiet for the whole call.
template <typename F>
Result<Volume> guarded(const std::string& what, F&& body) {
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetError(false);
  gdcm::Trace::SetDebug(false);
  try {
    return body();
  } catch (const std::exception& e) {
    return makeError(ErrorCode::InvalidFile, "'" + what + "': DICOM parsing failed: " + e.what());
  } catch (...) {
    return makeError(ErrorCode::InvalidFile, "'" + what + "': DICOM parsing failed (unknown exception)");
  }
}

}  // namespace

Result<Volume> readDicomSeries(const std::string& folder, const std::string& seriesUid) {
  return guarded(folder, [&] { return readSeriesUnchecked(folder, seriesUid); });
}

Result<Volume> readDicomSeriesOfFile(const std::string& file) {
  return guarded(file, [&]() -> Result<Volume> {
    if (!isRegularFile(file)) return makeError(ErrorCode::IoError, "'" + file + "': file does not exist");
    std::string whyNot;
    AF_ASSIGN(auto header, readSliceHeader(file, whyNot));
    if (!header) return makeError(ErrorCode::InvalidFile, "'" + file + "': not a DICOM image (" + whyNot + ")");
    const fs::path parent = fs::path(file).parent_path();
    auto volume = readSeriesUnchecked(parent.empty() ? "." : parent.string(), header->seriesUid);
    if (!volume.ok()) return volume.error().withContext("reading the series of '" + file + "'");
    return volume;
  });
}

}  // namespace af::io

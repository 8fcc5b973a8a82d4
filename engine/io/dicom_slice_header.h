// The per-file part of DICOM series reading: what one slice's header says about its grid.
// Internal to engine/io (dicom_series.cpp); GDCM types stay out of this header.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/math.h"
#include "core/result.h"

namespace af::io {

struct SliceHeader {
  std::string path;
  std::string seriesUid;  // SeriesInstanceUID, or "no-uid:<StudyInstanceUID>:<SeriesNumber>"
  int64_t rows = 0, columns = 0;
  int bitsAllocated = 0, pixelRepresentation = 0;
  double rowSpacingMm = 0.0;     // PixelSpacing[0]: distance between adjacent rows
  double columnSpacingMm = 0.0;  // PixelSpacing[1]: distance between adjacent columns
  Vec3 rowDirection{0.0};        // IOP[0..2]: direction of increasing column index (LPS)
  Vec3 columnDirection{0.0};     // IOP[3..5]: direction of increasing row index (LPS)
  Vec3 positionLps{0.0};         // ImagePositionPatient: centre of the first pixel
  double rescaleSlope = 1.0, rescaleIntercept = 0.0;
  double sliceThicknessMm = 0.0, spacingBetweenSlicesMm = 0.0;  // 0 when absent
  double alongNormalMm = 0.0;    // filled while sorting
  // Pixel Data as the element walk (dicom_element_walk.h) saw it before GDCM read the file:
  // the declared length and the bytes after its element header; checked before the pixels are read.
  bool pixelDataSeen = false;
  uint64_t pixelDataLength = 0, pixelDataRemaining = 0;
};

// Reads one file's header, stopping before the pixel data. Returns:
//  - an empty optional with `whyNot` set when the file is not a DICOM image (to be skipped);
//  - an error when it is a DICOM image whose geometry or pixel format is missing, malformed
//    or unsupported (such a file must not be silently dropped from a series);
//  - the header otherwise, after checking that the claimed slice size fits the file.
// The caller guards against GDCM exceptions.
Result<std::optional<SliceHeader>> readSliceHeader(const std::string& path, std::string& whyNot);

}  // namespace af::io

// Test-only: writes tiny synthetic DICOM slices (explicit VR little endian, MR image storage)
// with full control over every geometry tag, for unit tests and the bad-input corpus.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/result.h"

namespace af::test {

struct SynthSlice {
  int rows = 8, columns = 8;
  std::string seriesUid = "1.2.826.0.1.3680043.10.1001.1";
  int instanceNumber = 1;
  Vec3 positionLps{0.0};                 // ImagePositionPatient
  Vec3 rowDirection{1.0, 0.0, 0.0};      // IOP first triplet
  Vec3 columnDirection{0.0, 1.0, 0.0};   // IOP second triplet
  double rowSpacingMm = 0.5, columnSpacingMm = 0.75;  // PixelSpacing[0], [1]
  int bitsAllocated = 16;
  int pixelRepresentation = 0;
  bool writeRescale = false;
  double rescaleSlope = 1.0, rescaleIntercept = 0.0;
  double sliceThicknessMm = 2.0;
  // Stored values, rows * columns of them, row-major (column index fastest). Empty: a ramp.
  std::vector<int32_t> pixels;
  // Bytes cut from the end of the written file (truncated pixel data).
  size_t truncateBytes = 0;
  // When >= 0, the Pixel Data element holds this many zero bytes whatever Rows x Columns say.
  long pixelDataBytes = -1;
  bool omitPosition = false;  // leave out ImagePositionPatient
};

// The stored value synthesized at (column c, row r) of slice `instance` when pixels is empty.
int32_t rampValue(int c, int r, int instance);

Status writeSynthSlice(const SynthSlice& slice, const std::string& path);

// Writes `count` slices spaced `stepMm` apart along the normal (row x column) into `folder`,
// named slice_XX.dcm in an order shuffled relative to position (to exercise sorting).
Status writeSynthSeries(const std::string& folder, int count, double stepMm, const SynthSlice& base);

}  // namespace af::test

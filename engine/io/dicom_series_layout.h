// From the headers of one series' slices to the grid they form (engine/io/dicom_series.cpp):
// the slices must agree on what makes them one grid (Rows x Columns, PixelSpacing, orientation,
// pixel format), are sorted along the slice normal, must be evenly spaced on one line, and give
// worldFromVoxel (RAS), dims and the voxel type. No GDCM and no file access here: the fuzz
// target fuzz_dicom_layout drives it with arbitrary headers of the shape readSliceHeader
// guarantees.
#pragma once

#include <string>
#include <vector>

#include "core/volume.h"
#include "io/dicom_slice_header.h"

namespace af::io {

struct SeriesLayout {
  Dims3 dims;
  Mat4 worldFromVoxel = Mat4(1.0);
  VoxelType type = VoxelType::UInt16;
  double rescaleSlope = 1.0, rescaleIntercept = 0.0;
  bool rescaleDiffers = false;  // slices disagree on slope/intercept: stored as float32 physical values
  bool widen8 = false;          // signed 8-bit stored as int16
};

// "'<folder>': <problem>" as an InvalidFile error, and a path's file name: the series messages'
// common shape (also used by dicom_series.cpp).
Error seriesError(const std::string& folder, const std::string& problem);
std::string fileName(const std::string& path);

// Sorts `slices` along the normal (slice k of the volume is slices[k] afterwards). Errors are
// InvalidFile messages that name the folder and the offending files.
Result<SeriesLayout> planSeriesLayout(const std::string& folder, std::vector<SliceHeader>& slices);

}  // namespace af::io

// NIfTI-1 and NIfTI-2 reading (.nii and .nii.gz, single-file only).
//
// World placement (patient RAS mm): the sform when sform_code > 0, else the qform when
// qform_code > 0, else the NIfTI "method 1" / ANALYZE fallback diag(pixdim) with the origin at
// voxel (0,0,0), as the standard's "method 1" and libnifti define it. nibabel differs in that
// last case only: its `img.affine` flips x and centres the grid (ANALYZE convention).
//
// Voxel types: uint8, int16, uint16 and float32 load natively. int8 widens to int16 (exact).
// int32, uint32 and float64 convert to float32: integers above 2^24 in magnitude and float64
// values beyond float32's ~7 significant digits are rounded to the nearest float32; a finite
// float64 outside float32's range is an error. Everything else (int64, complex, RGB, ...) is
// Unsupported, naming the datatype.
//
// Scaling: scl_slope == 0 means "no scaling" (slope 1, intercept 0), as the standard says; a
// NaN or infinite slope or intercept is an InvalidFile error, not silently ignored.
//
// Only 3-D volumes: a 2-D image loads as one slice, but dim[4..7] must be 1. A 4-D file is an
// error rather than "first volume": silently picking one frame of a time series would hand the
// caller data they did not ask for.
#pragma once

#include <string>

#include "core/volume.h"

namespace af::io {

// What the header says, after validation; useful for `angiofuse info` and for tests.
struct NiftiHeaderInfo {
  int version = 1;            // 1 or 2
  bool byteSwapped = false;   // the file was written on a machine of the other byte order
  bool gzipCompressed = false;
  Dims3 dims;
  int datatype = 0;           // NIfTI DT_* code of the stored data
  int bytesPerStoredVoxel = 0;
  VoxelType voxelType = VoxelType::UInt8;  // type after conversion
  uint64_t voxOffsetBytes = 0;
  double rescaleSlope = 1.0, rescaleIntercept = 0.0;
  Mat4 worldFromVoxel = Mat4(1.0);
  std::string worldSource;    // "sform", "qform" or "pixdim"
  int sformCode = 0, qformCode = 0;
};

// Reads and validates only the header; allocates nothing that depends on the header's claims.
Result<NiftiHeaderInfo> readNiftiHeader(const std::string& path);
// Reads a whole 3-D volume. Errors name the path and the problem, and never throw.
Result<Volume> readNifti(const std::string& path);

}  // namespace af::io

// Test-only: writes NIfTI-1/2 files with hand-set header fields (things writeNifti never
// produces: qform-only, qfac -1, NIfTI-2, other byte order, int8/int32/float64, extensions).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nifti1.h>
#include <nifti2.h>

namespace af::test {

// A little-endian NIfTI-1 header for dims with the given datatype: pixdim 1, sform_code 0,
// qform_code 0, vox_offset 352, scl_slope 0.
nifti_1_header makeN1Header(int nx, int ny, int nz, int datatype, int bitpix);
nifti_2_header makeN2Header(int64_t nx, int64_t ny, int64_t nz, int datatype, int bitpix);

// Writes header + 4-byte extension flag (+ `extension` bytes if any) + data; gzip when
// the path ends in .gz. `swapBytes` writes every multi-byte field and voxel big-endian.
void writeN1File(const std::string& path, nifti_1_header header, const std::vector<uint8_t>& data,
                 bool swapBytes = false, const std::vector<uint8_t>& extension = {}, int bytesPerVoxel = 1);
void writeN2File(const std::string& path, const nifti_2_header& header, const std::vector<uint8_t>& data);

template <typename T>
std::vector<uint8_t> bytesOf(const std::vector<T>& values) {
  std::vector<uint8_t> out(values.size() * sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

}  // namespace af::test

#include "unit/io/nifti_fixture.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace af::test {

namespace {

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  gzFile f = gzopen(path.c_str(), gz ? "wb6" : "wbT");
  if (!f) throw std::runtime_error("cannot write " + path);
  if (!bytes.empty()) gzwrite(f, bytes.data(), unsigned(bytes.size()));
  gzclose(f);
}

template <typename T>
void swapField(T& v) {
  auto* p = reinterpret_cast<uint8_t*>(&v);
  std::reverse(p, p + sizeof(T));
}

void swapN1(nifti_1_header& h) {
  swapField(h.sizeof_hdr);
  swapField(h.extents);
  swapField(h.session_error);
  for (auto& d : h.dim) swapField(d);
  swapField(h.intent_p1); swapField(h.intent_p2); swapField(h.intent_p3);
  swapField(h.intent_code); swapField(h.datatype); swapField(h.bitpix); swapField(h.slice_start);
  for (auto& p : h.pixdim) swapField(p);
  swapField(h.vox_offset); swapField(h.scl_slope); swapField(h.scl_inter); swapField(h.slice_end);
  swapField(h.cal_max); swapField(h.cal_min); swapField(h.slice_duration); swapField(h.toffset);
  swapField(h.glmax); swapField(h.glmin);
  swapField(h.qform_code); swapField(h.sform_code);
  swapField(h.quatern_b); swapField(h.quatern_c); swapField(h.quatern_d);
  swapField(h.qoffset_x); swapField(h.qoffset_y); swapField(h.qoffset_z);
  for (int i = 0; i < 4; ++i) { swapField(h.srow_x[i]); swapField(h.srow_y[i]); swapField(h.srow_z[i]); }
}

}  // namespace

nifti_1_header makeN1Header(int nx, int ny, int nz, int datatype, int bitpix) {
  nifti_1_header h;
  std::memset(&h, 0, sizeof h);
  h.sizeof_hdr = 348;
  h.dim[0] = 3;
  h.dim[1] = short(nx);
  h.dim[2] = short(ny);
  h.dim[3] = short(nz);
  for (int i = 4; i < 8; ++i) h.dim[i] = 1;
  h.datatype = short(datatype);
  h.bitpix = short(bitpix);
  for (auto& p : h.pixdim) p = 1.0f;
  h.vox_offset = 352.0f;
  std::memcpy(h.magic, "n+1", 4);
  return h;
}

nifti_2_header makeN2Header(int64_t nx, int64_t ny, int64_t nz, int datatype, int bitpix) {
  nifti_2_header h;
  std::memset(&h, 0, sizeof h);
  h.sizeof_hdr = 540;
  const char magic[8] = {'n', '+', '2', '\0', '\r', '\n', '\032', '\n'};
  std::memcpy(h.magic, magic, 8);
  h.dim[0] = 3;
  h.dim[1] = nx;
  h.dim[2] = ny;
  h.dim[3] = nz;
  for (int i = 4; i < 8; ++i) h.dim[i] = 1;
  h.datatype = int16_t(datatype);
  h.bitpix = int16_t(bitpix);
  for (auto& p : h.pixdim) p = 1.0;
  h.vox_offset = 544;
  return h;
}

void writeN1File(const std::string& path, nifti_1_header header, const std::vector<uint8_t>& data, bool swapBytes,
                 const std::vector<uint8_t>& extension, int bytesPerVoxel) {
  std::vector<uint8_t> out(352, 0);
  if (!extension.empty()) {
    out[348] = 1;  // extension flag: extensions follow
    header.vox_offset = float(352 + extension.size());
  }
  std::vector<uint8_t> voxels = data;
  if (swapBytes) {
    swapN1(header);
    for (size_t i = 0; bytesPerVoxel > 1 && i + size_t(bytesPerVoxel) <= voxels.size(); i += size_t(bytesPerVoxel))
      std::reverse(voxels.begin() + long(i), voxels.begin() + long(i) + bytesPerVoxel);
  }
  std::memcpy(out.data(), &header, sizeof header);
  out.insert(out.end(), extension.begin(), extension.end());
  out.insert(out.end(), voxels.begin(), voxels.end());
  writeBytes(path, out);
}

void writeN2File(const std::string& path, const nifti_2_header& header, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> out(544, 0);
  std::memcpy(out.data(), &header, sizeof header);
  out.resize(size_t(header.vox_offset), 0);
  out.insert(out.end(), data.begin(), data.end());
  writeBytes(path, out);
}

}  // namespace af::test

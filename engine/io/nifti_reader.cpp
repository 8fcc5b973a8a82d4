#include "io/nifti_reader.h"

// libnifti2 (the NIfTI consortium's reference C library) supplies the header struct layouts for
// both versions, the byte-order swap of every field and the qform quaternion -> matrix maths
// (including qfac and the b^2+c^2+d^2 > 1 normalisation), which are easy to get subtly wrong.
// Its own read functions are not used: they repair bad values silently (a NaN or zero pixdim
// becomes 1, a negative vox_offset becomes 348, a NaN scl_slope becomes 0), print to stderr,
// and nifti_image_read(path, 1) allocates whatever the header claims. So this file reads the
// header bytes itself through zlib, validates every field it uses with a message naming the
// problem, and reads the voxel data in bounded chunks (GzInput::readExactly).
#include <nifti2_io.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io/file_util.h"

namespace af::io {

namespace {

// The fields this reader uses, widened to the NIfTI-2 types so both versions share the checks.
struct RawHeader {
  int version = 1;
  bool swapped = false;
  int64_t dim[8] = {};
  int datatype = 0;
  double pixdim[8] = {};
  double voxOffset = 0.0;
  double sclSlope = 0.0, sclInter = 0.0;
  int qformCode = 0, sformCode = 0;
  double quatern[3] = {}, qoffset[3] = {};
  double srow[3][4] = {};
};

constexpr int32_t kN1Size = 348, kN2Size = 540;
// Decompressed bytes a .nii.gz may hold after its voxels before the reader gives up on reaching
// the gzip trailer (16 MiB: a few milliseconds of inflate; writers put nothing there).
constexpr uint64_t kMaxBytesAfterVoxels = uint64_t(16) << 20;

int32_t byteSwapped32(int32_t v) {
  io::swapBytes(&v, 4, 1);
  return v;
}

template <typename H>
void copyCommon(const H& h, RawHeader& r) {
  for (int i = 0; i < 8; ++i) r.dim[i] = int64_t(h.dim[i]);
  for (int i = 0; i < 8; ++i) r.pixdim[i] = double(h.pixdim[i]);
  r.datatype = int(h.datatype);
  r.voxOffset = double(h.vox_offset);
  r.sclSlope = double(h.scl_slope);
  r.sclInter = double(h.scl_inter);
  r.qformCode = int(h.qform_code);
  r.sformCode = int(h.sform_code);
  r.quatern[0] = h.quatern_b; r.quatern[1] = h.quatern_c; r.quatern[2] = h.quatern_d;
  r.qoffset[0] = h.qoffset_x; r.qoffset[1] = h.qoffset_y; r.qoffset[2] = h.qoffset_z;
  for (int c = 0; c < 4; ++c) {
    r.srow[0][c] = h.srow_x[c];
    r.srow[1][c] = h.srow_y[c];
    r.srow[2][c] = h.srow_z[c];
  }
}

Error fileError(const std::string& path, const std::string& problem) {
  return makeError(ErrorCode::InvalidFile, "'" + path + "': " + problem);
}

std::string datatypeName(int code) {
  return std::string(nifti_datatype_string(code)) + " (datatype code " + std::to_string(code) + ")";
}

Result<RawHeader> parseRawHeader(io::GzInput& in) {
  const std::string& path = in.path();
  uint8_t bytes[kN2Size] = {};
  AF_ASSIGN(const size_t got, in.read(bytes, 4));
  if (got == 0) return fileError(path, "file is empty (not a NIfTI file)");
  if (got < 4) return fileError(path, "file has only " + std::to_string(got) + " bytes (not a NIfTI file)");
  int32_t sizeofHdr = 0;
  std::memcpy(&sizeofHdr, bytes, 4);
  RawHeader r;
  if (sizeofHdr == kN1Size || byteSwapped32(sizeofHdr) == kN1Size) r.version = 1;
  else if (sizeofHdr == kN2Size || byteSwapped32(sizeofHdr) == kN2Size) r.version = 2;
  else
    return fileError(path, "sizeof_hdr is " + std::to_string(sizeofHdr) +
                               " (a NIfTI-1 header says 348, NIfTI-2 540, in either byte order); not a NIfTI file");
  r.swapped = sizeofHdr != kN1Size && sizeofHdr != kN2Size;
  const size_t headerBytes = r.version == 1 ? kN1Size : kN2Size;
  AF_ASSIGN(const size_t rest, in.read(bytes + 4, headerBytes - 4));
  if (rest < headerBytes - 4)
    return fileError(path, "file ends after " + std::to_string(4 + rest) + " of the " + std::to_string(headerBytes) +
                               " bytes of its NIfTI-" + std::to_string(r.version) + " header");
  if (r.version == 1) {
    nifti_1_header h;
    std::memcpy(&h, bytes, sizeof h);
    if (r.swapped) nifti_swap_as_nifti1(&h);
    if (std::memcmp(h.magic, "ni1", 4) == 0)
      return makeError(ErrorCode::Unsupported, "'" + path + "': NIfTI-1 header/image pair (.hdr/.img) is not supported; "
                                                            "convert it to a single .nii file");
    if (std::memcmp(h.magic, "n+1", 4) != 0)
      return fileError(path, "NIfTI-1 magic is not \"n+1\" (an ANALYZE 7.5 file or a corrupt header)");
    copyCommon(h, r);
  } else {
    nifti_2_header h;
    std::memcpy(&h, bytes, sizeof h);
    if (r.swapped) nifti_swap_as_nifti2(&h);
    static const char kMagic2[8] = {'n', '+', '2', '\0', '\r', '\n', '\032', '\n'};
    if (std::memcmp(h.magic, "ni2", 4) == 0)
      return makeError(ErrorCode::Unsupported, "'" + path + "': NIfTI-2 header/image pair is not supported");
    if (std::memcmp(h.magic, kMagic2, 8) != 0)
      return fileError(path, "NIfTI-2 magic is not \"n+2\\0\\r\\n\\032\\n\" (corrupt header or mangled line endings)");
    copyCommon(h, r);
  }
  return r;
}

// Maps the stored datatype to the voxel type this engine keeps (see the header comment).
Result<VoxelType> voxelTypeForDatatype(const std::string& path, int datatype) {
  switch (datatype) {
    case DT_UINT8: return VoxelType::UInt8;
    case DT_INT16:
    case DT_INT8: return VoxelType::Int16;
    case DT_UINT16: return VoxelType::UInt16;
    case DT_FLOAT32:
    case DT_INT32:
    case DT_UINT32:
    case DT_FLOAT64: return VoxelType::Float32;
    default: break;
  }
  return makeError(ErrorCode::Unsupported, "'" + path + "': NIfTI datatype " + datatypeName(datatype) +
                                               " is not supported (supported: uint8, int8, int16, uint16, "
                                               "int32, uint32, float32, float64)");
}

int storedBytes(int datatype) {
  int nbyper = 0, swapsize = 0;
  nifti_datatype_sizes(datatype, &nbyper, &swapsize);
  return nbyper;
}

Result<Mat4> worldFromHeader(const std::string& path, const RawHeader& r, std::string& source) {
  for (int a = 1; a <= 3; ++a)
    if (!std::isfinite(r.pixdim[a]) || !(r.pixdim[a] > 0.0))
      return fileError(path, "pixdim[" + std::to_string(a) + "] (voxel spacing) is " + io::formatNumber(r.pixdim[a]) +
                                 " (must be finite and > 0)");
  Mat4 m(1.0);
  if (r.sformCode > 0) {
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 4; ++c) {
        if (!std::isfinite(r.srow[row][c]))
          return fileError(path, std::string("sform srow_") + "xyz"[row] + "[" + std::to_string(c) + "] is " +
                                     io::formatNumber(r.srow[row][c]));
        m[c][row] = r.srow[row][c];  // glm is column-major: m[column][row]
      }
    source = "sform";
  } else if (r.qformCode > 0) {
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(r.quatern[i]) || !std::isfinite(r.qoffset[i]))
        return fileError(path, "qform quaternion or offset has NaN or inf");
    // The standard allows only qfac = -1 or 1 and says to treat anything else as 1.
    const double qfac = r.pixdim[0] == -1.0 ? -1.0 : 1.0;
    const nifti_dmat44 q = nifti_quatern_to_dmat44(r.quatern[0], r.quatern[1], r.quatern[2], r.qoffset[0], r.qoffset[1],
                                                   r.qoffset[2], r.pixdim[1], r.pixdim[2], r.pixdim[3], qfac);
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 4; ++c) m[c][row] = q.m[row][c];
    source = "qform";
  } else {
    m = Volume::axisAlignedWorldFromVoxel(Vec3(r.pixdim[1], r.pixdim[2], r.pixdim[3]), Vec3(0.0));
    source = "pixdim";
  }
  AF_TRY(validateWorldFromVoxel(m, "'" + path + "': " + source));
  return m;
}

}  // namespace

namespace {
Result<NiftiHeaderInfo> readNiftiHeaderFrom(io::GzInput& in) {
  const std::string& path = in.path();
  AF_ASSIGN(const RawHeader r, parseRawHeader(in));
  NiftiHeaderInfo info;
  info.version = r.version;
  info.byteSwapped = r.swapped;
  info.gzipCompressed = in.compressed();
  info.sformCode = r.sformCode;
  info.qformCode = r.qformCode;

  const int64_t ndim = r.dim[0];
  if (ndim < 1 || ndim > 7) return fileError(path, "dim[0] (number of dimensions) is " + std::to_string(ndim) + " (must be 1..7)");
  // Axes beyond dim[0] are ignored by the standard; they count as 1.
  auto dimAt = [&](int i) { return i <= ndim ? r.dim[i] : int64_t(1); };
  info.dims = Dims3{dimAt(1), dimAt(2), dimAt(3)};
  AF_TRY(validateDims(info.dims, "'" + path + "': NIfTI header"));
  for (int i = 4; i <= ndim; ++i)
    if (r.dim[i] != 1)
      return makeError(ErrorCode::Unsupported, "'" + path + "': dim[" + std::to_string(i) + "] is " + std::to_string(r.dim[i]) +
                                                   "; only 3-D volumes are supported (a 4-D series must be split first)");

  info.datatype = r.datatype;
  AF_ASSIGN(info.voxelType, voxelTypeForDatatype(path, r.datatype));
  info.bytesPerStoredVoxel = storedBytes(r.datatype);

  const double minOffset = r.version == 1 ? kN1Size : kN2Size;
  if (!std::isfinite(r.voxOffset) || r.voxOffset < minOffset || r.voxOffset != std::floor(r.voxOffset) ||
      r.voxOffset > double(int64_t(1) << 40))
    return fileError(path, "vox_offset is " + io::formatNumber(r.voxOffset) + " (must be a whole number of bytes >= " +
                               io::formatNumber(minOffset) + ", the header size)");
  info.voxOffsetBytes = uint64_t(r.voxOffset);

  if (!std::isfinite(r.sclSlope))
    return fileError(path, "scl_slope is " + io::formatNumber(r.sclSlope) + " (must be finite; 0 means no scaling)");
  if (!std::isfinite(r.sclInter))
    return fileError(path, "scl_inter is " + io::formatNumber(r.sclInter) + " (must be finite)");
  info.rescaleSlope = r.sclSlope == 0.0 ? 1.0 : r.sclSlope;
  info.rescaleIntercept = r.sclSlope == 0.0 ? 0.0 : r.sclInter;

  AF_ASSIGN(info.worldFromVoxel, worldFromHeader(path, r, info.worldSource));
  return info;
}

}  // namespace

Result<NiftiHeaderInfo> readNiftiHeader(const std::string& path) {
  AF_ASSIGN(io::GzInput in, io::GzInput::open(path));
  return readNiftiHeaderFrom(in);
}

namespace {

template <typename From, typename To>
void convertInto(const uint8_t* src, size_t count, uint8_t* dst) {
  for (size_t i = 0; i < count; ++i) {
    From v;
    std::memcpy(&v, src + i * sizeof(From), sizeof(From));
    const To t = To(v);
    std::memcpy(dst + i * sizeof(To), &t, sizeof(To));
  }
}

// Converts stored voxels to the engine's type. Returns false if a float64 value overflows float32.
bool convertVoxels(int datatype, const std::vector<uint8_t>& stored, size_t count, std::vector<uint8_t>& out) {
  switch (datatype) {
    case DT_INT8: convertInto<int8_t, int16_t>(stored.data(), count, out.data()); return true;
    case DT_INT32: convertInto<int32_t, float>(stored.data(), count, out.data()); return true;
    case DT_UINT32: convertInto<uint32_t, float>(stored.data(), count, out.data()); return true;
    case DT_FLOAT64: {
      const double maxF = double(std::numeric_limits<float>::max());
      for (size_t i = 0; i < count; ++i) {
        double v;
        std::memcpy(&v, stored.data() + i * 8, 8);
        if (std::isfinite(v) && std::abs(v) > maxF) return false;
      }
      convertInto<double, float>(stored.data(), count, out.data());
      return true;
    }
    default: return false;
  }
}

}  // namespace

Result<Volume> readNifti(const std::string& path) {
  AF_ASSIGN(io::GzInput in, io::GzInput::open(path));
  AF_ASSIGN(const NiftiHeaderInfo info, readNiftiHeaderFrom(in));
  if (info.bytesPerStoredVoxel <= 0) return fileError(path, "datatype has no voxel size");
  const uint64_t count = uint64_t(info.dims.count());
  const uint64_t dataBytes = count * uint64_t(info.bytesPerStoredVoxel);
  if (!info.gzipCompressed) {
    // A plain file's size is known up front: fail before reading anything.
    AF_ASSIGN(const uint64_t fileBytes, io::fileSizeBytes(path));
    if (fileBytes < info.voxOffsetBytes + dataBytes)
      return fileError(path, "file ends after " + std::to_string(fileBytes) + " bytes but the header needs " +
                                 std::to_string(info.voxOffsetBytes) + " + " + std::to_string(dataBytes) +
                                 " bytes (vox_offset + " + std::to_string(info.dims.x) + " x " +
                                 std::to_string(info.dims.y) + " x " + std::to_string(info.dims.z) + " x " +
                                 std::to_string(info.bytesPerStoredVoxel) + " bytes of voxel data)");
  }
  AF_TRY(in.skipTo(info.voxOffsetBytes));  // extensions (if any) are skipped, never parsed
  const bool native = storedBytes(info.datatype) == int(voxelTypeSize(info.voxelType)) && info.datatype != DT_INT32 &&
                      info.datatype != DT_UINT32;
  std::vector<uint8_t> stored;
  if (!native || info.gzipCompressed) {
    // A gzip stream's length is unknown until read: let the buffer grow with the real data.
    AF_ASSIGN(stored, in.readExactly(dataBytes, "voxel data"));
    // zlib checks the CRC-32 and length only when it reaches the trailer: stopping at the last
    // voxel let a damaged file whose voxels differ load without a word. Extra bytes after the
    // voxels are allowed (as in plain files), up to a bound that keeps the check cheap.
    AF_TRY(in.verifyGzipEnd(kMaxBytesAfterVoxels, "voxel data"));
  }
  // Geometry and scaling were validated above; create() allocates the final buffer only now,
  // when the data is known to exist (plain file size checked, or the stream fully read).
  AF_ASSIGN(Volume volume, Volume::create(info.dims, info.voxelType, info.worldFromVoxel, info.rescaleSlope,
                                          info.rescaleIntercept));
  if (native && !info.gzipCompressed) {
    AF_ASSIGN(const size_t got, in.read(volume.bytes().data(), size_t(dataBytes)));
    if (got != dataBytes)
      return fileError(path, "file ends after " + std::to_string(got) + " of " + std::to_string(dataBytes) +
                                 " bytes of voxel data (it shrank while being read?)");
  } else if (native) {
    volume.bytes().swap(stored);
  }
  uint8_t* target = native ? volume.bytes().data() : stored.data();
  if (info.byteSwapped && info.bytesPerStoredVoxel > 1)
    io::swapBytes(target, size_t(info.bytesPerStoredVoxel), size_t(count));
  if (!native && !convertVoxels(info.datatype, stored, size_t(count), volume.bytes()))
    return fileError(path, "float64 voxel values exceed the float32 range this engine stores");
  return volume;
}

}  // namespace af::io

#include "io/nifti_writer.h"

// libnifti2 provides the header struct (exact NIfTI-1 layout) and the matrix -> quaternion
// decomposition for the qform; the bytes are written here so that every failure is reported
// (nifti_image_write returns void) and the write is atomic.
#include <nifti2_io.h>

#include <cstring>

#include "io/file_util.h"

namespace af::io {

namespace {

int datatypeFor(VoxelType type) {
  switch (type) {
    case VoxelType::UInt8: return DT_UINT8;
    case VoxelType::Int16: return DT_INT16;
    case VoxelType::UInt16: return DT_UINT16;
    case VoxelType::Float32: return DT_FLOAT32;
  }
  return DT_UNKNOWN;
}

nifti_1_header makeHeader(const Volume& volume) {
  nifti_1_header h;
  std::memset(&h, 0, sizeof h);
  h.sizeof_hdr = 348;
  std::memcpy(h.magic, "n+1", 4);
  h.dim[0] = 3;
  h.dim[1] = short(volume.dims().x);
  h.dim[2] = short(volume.dims().y);
  h.dim[3] = short(volume.dims().z);
  for (int i = 4; i < 8; ++i) h.dim[i] = 1;
  h.datatype = short(datatypeFor(volume.type()));
  h.bitpix = short(8 * volume.voxelSize());
  h.vox_offset = 352.0f;  // 348-byte header + 4-byte extension flag (no extensions)
  h.scl_slope = float(volume.rescaleSlope());
  h.scl_inter = float(volume.rescaleIntercept());
  h.xyzt_units = NIFTI_UNITS_MM;
  std::strncpy(h.descrip, "angiofuse", sizeof h.descrip - 1);

  const Mat4& m = volume.worldFromVoxel();
  const Vec3 spacing = volume.spacingMm();
  h.pixdim[1] = float(spacing.x);
  h.pixdim[2] = float(spacing.y);
  h.pixdim[3] = float(spacing.z);
  for (int i = 4; i < 8; ++i) h.pixdim[i] = 1.0f;
  for (int c = 0; c < 4; ++c) {
    h.srow_x[c] = float(m[c][0]);
    h.srow_y[c] = float(m[c][1]);
    h.srow_z[c] = float(m[c][2]);
  }
  h.sform_code = NIFTI_XFORM_SCANNER_ANAT;

  nifti_dmat44 r;
  for (int row = 0; row < 4; ++row)
    for (int c = 0; c < 4; ++c) r.m[row][c] = m[c][row];
  double qb, qc, qd, qx, qy, qz, dx, dy, dz, qfac;
  nifti_dmat44_to_quatern(r, &qb, &qc, &qd, &qx, &qy, &qz, &dx, &dy, &dz, &qfac);
  h.quatern_b = float(qb);
  h.quatern_c = float(qc);
  h.quatern_d = float(qd);
  h.qoffset_x = float(qx);
  h.qoffset_y = float(qy);
  h.qoffset_z = float(qz);
  h.pixdim[0] = float(qfac);
  h.qform_code = NIFTI_XFORM_SCANNER_ANAT;
  return h;
}

}  // namespace

Status writeNifti(const Volume& volume, const std::string& path) {
  const bool gz = io::hasSuffix(path, ".nii.gz");
  if (!gz && !io::hasSuffix(path, ".nii"))
    return makeError(ErrorCode::InvalidArgument, "cannot write '" + path + "' as NIfTI: the name must end in .nii or .nii.gz");
  const Dims3& d = volume.dims();
  AF_TRY(validateDims(d, "writing '" + path + "'"));
  if (d.x > 32767 || d.y > 32767 || d.z > 32767)
    return makeError(ErrorCode::Unsupported, "cannot write '" + path + "': NIfTI-1 holds at most 32767 voxels per axis");
  if (volume.bytes().size() != size_t(d.count()) * volume.voxelSize())
    return makeError(ErrorCode::InvalidArgument, "cannot write '" + path + "': the volume's buffer does not match its dims");
  AF_TRY(validateWorldFromVoxel(volume.worldFromVoxel(), "writing '" + path + "'"));

  const nifti_1_header header = makeHeader(volume);
  uint8_t headerBytes[352] = {};
  std::memcpy(headerBytes, &header, sizeof header);  // bytes 348..351: extension flag 0

  // Level 6 is zlib's default: most of the size reduction of level 9 at a fraction of the time.
  AF_ASSIGN(io::AtomicFile out, io::AtomicFile::create(path, gz ? 6 : 0));
  AF_TRY(out.write(headerBytes, sizeof headerBytes));
  // NIfTI has no byte-order flag: readers detect it from sizeof_hdr, so host order is valid.
  AF_TRY(out.write(volume.bytes().data(), volume.bytes().size()));
  return out.commit();
}

}  // namespace af::io

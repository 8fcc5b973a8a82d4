// NIfTI-1 writing: .nii (plain) or .nii.gz (gzip) chosen by the path's extension.
//
// The file holds the native voxel type (uint8, int16, uint16, float32) in host byte order,
// scl_slope/scl_inter from the volume and worldFromVoxel as both the sform and the qform. NIfTI-1
// stores all of these as float32: values that are not exact in float32 come back rounded (the
// voxels are always bit-exact). The qform is the nearest rotation + qfac (it cannot express
// shear); both carry code NIFTI_XFORM_SCANNER_ANAT. The data goes to a hidden temporary file
// in the same folder that is renamed over the target only after every byte was written and
// closed, so a failed write leaves no partial file that looks valid.
#pragma once

#include <string>

#include "core/volume.h"

namespace af::io {

Status writeNifti(const Volume& volume, const std::string& path);

}  // namespace af::io

// One entry point for every volume format, chosen by what the path is:
//   a folder               -> the DICOM series in it (readDicomSeries)
//   *.nii, *.nii.gz        -> NIfTI-1/2 (readNifti)
//   *.json, *.raw          -> raw voxels + JSON sidecar (readRawVolume)
//   *.dcm                  -> the series that this one file belongs to, read from its folder;
//                             other series in the same folder are ignored, not merged
// Anything else is an InvalidArgument error. Every message names the path; nothing throws.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/volume.h"

namespace af::io {

Result<Volume> readVolume(const std::string& path);
// Writes by extension: .nii / .nii.gz (NIfTI-1) or .raw / .json (raw + sidecar).
Status writeVolume(const Volume& volume, const std::string& path);

// Summary for `angiofuse info`: dims, spacing_mm, voxel_type, rescale_slope,
// rescale_intercept, world_from_voxel (row-major), world_bounds_mm {min, max} of the grid's
// outer faces, value_range {min, max} in physical units (NaN/inf voxels ignored).
nlohmann::json volumeInfoJson(const Volume& volume);

}  // namespace af::io

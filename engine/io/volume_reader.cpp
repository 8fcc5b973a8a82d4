#include "io/volume_reader.h"

#include <cmath>
#include <filesystem>

#include "io/dicom_series.h"
#include "io/file_util.h"
#include "io/nifti_reader.h"
#include "io/nifti_writer.h"
#include "io/raw_volume.h"

namespace af::io {

namespace {

// The readers already return Results; this only stops an unexpected exception (bad_alloc on
// a legitimately huge volume, a library bug) from escaping to the caller.
template <typename F>
auto noThrow(const std::string& path, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return makeError(ErrorCode::IoError, "'" + path + "': out of memory");
  } catch (const std::exception& e) {
    return makeError(ErrorCode::InvalidFile, "'" + path + "': " + e.what());
  }
}

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

Result<Volume> readVolume(const std::string& path) {
  return noThrow(path, [&]() -> Result<Volume> {
    if (path.empty()) return makeError(ErrorCode::InvalidArgument, "no volume path given");
    if (isDirectory(path)) return readDicomSeries(path);
    if (!std::filesystem::exists(path)) return makeError(ErrorCode::IoError, "'" + path + "': no such file or folder");
    if (hasSuffix(path, ".nii") || hasSuffix(path, ".nii.gz")) return readNifti(path);
    if (hasSuffix(path, ".json") || hasSuffix(path, ".raw")) return readRawVolume(path);
    if (hasSuffix(path, ".dcm")) return readDicomSeriesOfFile(path);
    return makeError(ErrorCode::InvalidArgument,
                     "'" + path + "': unknown volume format (expected a DICOM folder, .dcm, .nii, .nii.gz, .json or .raw)");
  });
}

Status writeVolume(const Volume& volume, const std::string& path) {
  return noThrow(path, [&]() -> Status {
    if (hasSuffix(path, ".nii") || hasSuffix(path, ".nii.gz")) return writeNifti(volume, path);
    if (hasSuffix(path, ".json") || hasSuffix(path, ".raw")) return writeRawVolume(volume, path);
    return makeError(ErrorCode::InvalidArgument,
                     "cannot write '" + path + "': unknown volume format (expected .nii, .nii.gz, .json or .raw)");
  });
}

nlohmann::json volumeInfoJson(const Volume& volume) {
  using nlohmann::json;
  json j;
  const Dims3& d = volume.dims();
  j["dims"] = {d.x, d.y, d.z};
  const Vec3 spacing = volume.spacingMm();
  j["spacing_mm"] = {spacing.x, spacing.y, spacing.z};
  j["voxel_type"] = voxelTypeName(volume.type());
  j["rescale_slope"] = volume.rescaleSlope();
  j["rescale_intercept"] = volume.rescaleIntercept();
  j["world_from_voxel"] = json::array();
  for (const auto& row : toRowMajor(volume.worldFromVoxel())) j["world_from_voxel"].push_back(row);
  Vec3 lo, hi;
  volume.worldBounds(lo, hi);
  j["world_bounds_mm"] = {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}};
  // An all-NaN float volume has no range: report null rather than inf, which JSON cannot hold.
  const ValueRange range = volume.voxelCount() > 0 ? volume.valueRange() : ValueRange{};
  j["value_range"] = {{"min", finiteOrNull(range.min)}, {"max", finiteOrNull(range.max)}};
  return j;
}

}  // namespace af::io

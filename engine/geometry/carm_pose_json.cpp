#include "geometry/carm_pose_json.h"

#include <filesystem>

#include "geometry/json_util.h"

namespace af::geometry {
namespace {

using json_util::fileError;

Status optionalNumber(const nlohmann::json& j, const char* key, double& out, const std::string& what) {
  if (!j.contains(key)) return {};
  AF_ASSIGN(out, json_util::getNumber(j, key, what));
  return {};
}

Result<CarmPoseFile> parseBody(const nlohmann::json& j, const std::string& baseDir) {
  if (!j.is_object()) return fileError("a C-arm pose must be a JSON object");
  AF_TRY(json_util::checkKeys(j, {"primary_deg", "secondary_deg", "detector_rotation_deg", "sid_mm",
                                  "sod_mm", "detector_px", "pixel_mm", "principal_point_offset_mm",
                                  "table_offset_mm", "isocenter_mm", "clip_near_mm", "clip_far_mm",
                                  "calibration"}, "pose"));
  CarmPoseFile file;
  CarmPose& p = file.pose;
  AF_ASSIGN(p.primaryDeg, json_util::getNumber(j, "primary_deg", "pose"));
  AF_ASSIGN(p.secondaryDeg, json_util::getNumber(j, "secondary_deg", "pose"));
  AF_ASSIGN(p.sidMm, json_util::getNumber(j, "sid_mm", "pose"));
  AF_ASSIGN(p.sodMm, json_util::getNumber(j, "sod_mm", "pose"));
  AF_TRY(optionalNumber(j, "detector_rotation_deg", p.detectorRotationDeg, "pose"));
  AF_TRY(optionalNumber(j, "clip_near_mm", p.clipNearMm, "pose"));
  AF_TRY(optionalNumber(j, "clip_far_mm", p.clipFarMm, "pose"));

  if (!j.contains("detector_px") || !j["detector_px"].is_array() || j["detector_px"].size() != 2)
    return fileError("pose: 'detector_px' must be [width, height]");
  AF_ASSIGN(p.detectorWidthPx, json_util::getInt(j["detector_px"][0], "pose: 'detector_px'[0]"));
  AF_ASSIGN(p.detectorHeightPx, json_util::getInt(j["detector_px"][1], "pose: 'detector_px'[1]"));

  if (j.contains("pixel_mm") && j["pixel_mm"].is_number()) {
    AF_ASSIGN(const double pitch, json_util::getNumber(j, "pixel_mm", "pose"));
    p.pixelPitchMm = Vec2(pitch, pitch);
  } else {
    double pitch[2];
    AF_TRY(json_util::getNumbers(j, "pixel_mm", pitch, 2, "pose (a number or [u, v])"));
    p.pixelPitchMm = Vec2(pitch[0], pitch[1]);
  }
  if (j.contains("principal_point_offset_mm")) {
    double o[2];
    AF_TRY(json_util::getNumbers(j, "principal_point_offset_mm", o, 2, "pose"));
    p.principalPointOffsetMm = Vec2(o[0], o[1]);
  }
  if (j.contains("table_offset_mm")) {
    AF_ASSIGN(p.tableOffsetMm, json_util::getVec3(j, "table_offset_mm", "pose"));
  }
  if (j.contains("isocenter_mm")) {
    AF_ASSIGN(p.isocenterMm, json_util::getVec3(j, "isocenter_mm", "pose"));
  }
  if (j.contains("calibration")) {
    AF_ASSIGN(const std::string name, json_util::getFileName(j, "calibration", "pose"));
    const std::filesystem::path cal = name;
    file.calibrationPath = (cal.is_absolute() || baseDir.empty()) ? cal.string()
                                                                   : (std::filesystem::path(baseDir) / cal).string();
  }
  const Status valid = validateCarmPose(p);
  if (!valid.ok()) return fileError(valid.error().message);
  return file;
}

}  // namespace

Result<CarmPoseFile> carmPoseFromJson(const nlohmann::json& json, const std::string& sourceName,
                                      const std::string& baseDir) {
  auto r = parseBody(json, baseDir);
  if (!r.ok()) return r.error().withContext("reading C-arm pose '" + sourceName + "'");
  return r;
}

nlohmann::json carmPoseToJson(const CarmPose& p, const std::string& calibrationPath) {
  nlohmann::json j;
  j["primary_deg"] = p.primaryDeg;
  j["secondary_deg"] = p.secondaryDeg;
  j["detector_rotation_deg"] = p.detectorRotationDeg;
  j["sid_mm"] = p.sidMm;
  j["sod_mm"] = p.sodMm;
  j["detector_px"] = {p.detectorWidthPx, p.detectorHeightPx};
  if (p.pixelPitchMm.x == p.pixelPitchMm.y)
    j["pixel_mm"] = p.pixelPitchMm.x;
  else
    j["pixel_mm"] = {p.pixelPitchMm.x, p.pixelPitchMm.y};
  j["principal_point_offset_mm"] = {p.principalPointOffsetMm.x, p.principalPointOffsetMm.y};
  j["table_offset_mm"] = {p.tableOffsetMm.x, p.tableOffsetMm.y, p.tableOffsetMm.z};
  j["isocenter_mm"] = {p.isocenterMm.x, p.isocenterMm.y, p.isocenterMm.z};
  j["clip_near_mm"] = p.clipNearMm;
  j["clip_far_mm"] = p.clipFarMm;
  if (!calibrationPath.empty()) j["calibration"] = calibrationPath;
  return j;
}

Result<CarmPoseFile> loadCarmPoseFile(const std::string& path) {
  auto text = json_util::readTextFile(path);
  if (!text.ok()) return text.error().withContext("reading C-arm pose");
  auto parsed = json_util::parseJson(text.value());
  if (!parsed.ok()) return parsed.error().withContext("reading C-arm pose '" + path + "'");
  return carmPoseFromJson(parsed.value(), path, std::filesystem::path(path).parent_path().string());
}

Result<CarmPose> loadCarmPose(const std::string& path) {
  AF_ASSIGN(CarmPoseFile file, loadCarmPoseFile(path));
  return file.pose;
}

Status saveCarmPose(const std::string& path, const CarmPose& pose, const std::string& calibrationPath) {
  AF_TRY(validateCarmPose(pose));
  return json_util::writeTextFile(path, carmPoseToJson(pose, calibrationPath).dump(2) + "\n");
}

}  // namespace af::geometry

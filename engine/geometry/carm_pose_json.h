// C-arm pose files (POSE.json), read by every command that takes --carm POSE.json.
//
//   {
//     "primary_deg": 30,                  // required, LAO > 0 / RAO < 0, [-180, 180]
//     "secondary_deg": 20,                // required, CRA > 0 / CAUD < 0, [-90, 90]
//     "sid_mm": 1200,                     // required
//     "sod_mm": 800,                      // required, 0 < SOD < SID
//     "detector_px": [1024, 1024],        // required, [width (columns), height (rows)]
//     "pixel_mm": 0.3,                    // required, or [u, v] for non-square pixels
//     "detector_rotation_deg": 0,         // optional, default 0
//     "principal_point_offset_mm": [0, 0],// optional, central ray hit from the detector centre
//     "table_offset_mm": [0, 0, 0],       // optional, table translation (world axes)
//     "isocenter_mm": [0, 0, 0],          // optional, world point
//     "clip_near_mm": 50, "clip_far_mm": 2000,  // optional, Vulkan depth range from the source
//     "calibration": "table.json"         // optional, relative to the pose file's folder
//   }
// Meanings and conventions: carm_pose.h. Unknown keys are errors.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/result.h"
#include "geometry/carm_pose.h"

namespace af::geometry {

struct CarmPoseFile {
  CarmPose pose;
  std::string calibrationPath;  // resolved against the pose file's folder; empty: ideal geometry
};

// sourceName appears in messages. Relative "calibration" paths resolve against baseDir.
Result<CarmPoseFile> carmPoseFromJson(const nlohmann::json& json, const std::string& sourceName,
                                      const std::string& baseDir = "");
nlohmann::json carmPoseToJson(const CarmPose& pose, const std::string& calibrationPath = "");

Result<CarmPoseFile> loadCarmPoseFile(const std::string& path);
// The pose only (a "calibration" entry is checked for type but not loaded).
Result<CarmPose> loadCarmPose(const std::string& path);
Status saveCarmPose(const std::string& path, const CarmPose& pose, const std::string& calibrationPath = "");

}  // namespace af::geometry

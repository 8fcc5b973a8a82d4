// Calibration table files (JSON). Strict: a table with a missing, non-finite, duplicate or
// off-grid entry is rejected with a message naming the file and the sample; nothing is averaged
// away or filled in.
//
// Format (version 1), one object per sample, in any order:
//   {
//     "format": "angiofuse-carm-calibration",
//     "version": 1,
//     "description": "free text (optional)",
//     "samples": [
//       {"primary_deg": -180, "secondary_deg": -90,
//        "rotation_deg": [rx, ry, rz],          // rotation vector, degrees, gantry frame
//        "source_offset_mm": [x, y, z],         // gantry frame
//        "detector_offset_mm": [x, y, z]},      // gantry frame; y = SID deviation
//       ...
//     ]
//   }
// The grid is recovered from the samples: the distinct primary and secondary angles must each be
// evenly spaced (to 1e-6 deg) and every (primary, secondary) pair must appear exactly once.
// Unknown keys are errors (a misspelt key must not silently fall back to zero deviation).
#pragma once

#include <string>

#include "core/result.h"
#include "geometry/calibration.h"

namespace af::geometry {

inline constexpr const char* kCalibrationFormat = "angiofuse-carm-calibration";

// sourceName is used in messages ("reading 'x.json': ...").
Result<CalibrationTable> parseCalibrationJson(const std::string& text, const std::string& sourceName);
// Compact text, one sample per line, doubles written to round-trip exactly.
std::string calibrationToJson(const CalibrationTable& table);

Result<CalibrationTable> loadCalibration(const std::string& path);
Status saveCalibration(const std::string& path, const CalibrationTable& table);

}  // namespace af::geometry

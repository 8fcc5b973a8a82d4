// Per-frame records of a trace session, their statistics, and the CSV / JSON / plot outputs.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/session/frame_helpers.h"
#include "core/result.h"

namespace af::trace {

struct FrameRecord {
  int index = 0;
  std::string phase;     // still, fluoro_only, carm_moving, slab_moving
  std::string category;  // still, fluoro_only, moving (the DESIGN.md summary keys)
  double cpuMs = 0.0;    // wall time of the whole frame (render + upsample)
  double processCpuMs = -1.0;  // CPU time of all the process's threads during it, where measured
  double gpuMs = 0.0, meshMs = 0.0, slabMs = 0.0, blendMs = 0.0, copyMs = 0.0;
  int slices = 0;
  double errorMeanAbs = -1.0;  // against the full-resolution frame, where measured
  double errorPsnrDb = -1.0;
};

using app::Percentiles;  // apps/session/frame_helpers.h, shared with the viewer
using app::percentiles;

nlohmann::json summaryJson(const std::vector<FrameRecord>& frames);
Status writeCsv(const std::vector<FrameRecord>& frames, const std::string& path);
// Writes the document through a temporary file renamed into place (no half-written JSON).
Status writeJsonAtomic(const nlohmann::json& doc, const std::string& path);

struct QualityPoint {
  std::string label;
  double ms = 0.0, meanAbsError = 0.0;
};
// Frame time over the session (one colour per phase) and time against error.
Status plotFrameTimes(const std::vector<FrameRecord>& frames, const std::string& path);
Status plotTimeAgainstError(const std::vector<QualityPoint>& points, const std::string& path);

}  // namespace af::trace

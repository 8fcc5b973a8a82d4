// The analysis report (REPORT.json of `angiofuse analyze`), in world mm of the analysed volume:
//
//   {"format": "angiofuse-vessel-report", "version": 1,
//    "volume_mm3": V,                       // lumen volume enclosed by the half-maximum wall mesh
//    "psf_sigma_mm": s,                     // estimated point spread used for the blur correction (0: none)
//    "thresholds": {"lower", "upper", "background", "lumen"},
//    "thin_vessels": {"added_voxels", "threshold", "noise_sigma"},  // thin_vessels.h (field units)
//    "segments": [{"id", "from_node", "to_node", "length_mm",
//                  "points_mm": [[x, y, z], ...],
//                  "diameter_mm": [...],        // mean diameter in the normal plane at each point
//                  "min_diameter_mm": [...], "max_diameter_mm": [...],
//                  "wall_found": [true|false, ...]}],  // false: thinner than the blur, from contrast
//    "stenoses": [{"segment", "degree_percent", "length_mm", "location_mm": [x, y, z],
//                  "min_diameter_mm", "reference_diameter_mm",
//                  "resolution_mm", "below_resolution": true|false}],  // see below
//    "aneurysms": [{"segment", "dome_height_mm", "dome_width_mm", "neck_width_mm", "aspect_ratio",
//                   "volume_mm3", "neck_centre_mm": [x, y, z], "neck_normal": [x, y, z]}],
//    "timings_ms": {...}}
// Definitions: cross_section.h (diameters), stenosis.h (NASCET degree, length), aneurysm.h.
//
// below_resolution: the lesion's reference diameter is under resolution_mm, the larger of 2
// voxels (the grid's size in its normal plane) and the point spread's full width at half
// maximum (stenosis.h). Diameters there are not measured within 5 %, and a thin vessel's
// measure varies along it with where its axis falls between voxel centres, which reads as
// narrowing: on the seeded 3DRA phantom, which has no stenosis, 30 of the 32 lesions found
// outside the nidus and the sac are of that kind. They are listed, not dropped, so that a
// narrowing of a small vessel is still there to be looked at, but a viewer or a summary should
// show them apart from the measured stenoses ("narrowing of a vessel below the resolution"),
// with no degree to act on.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/vessel_analysis.h"

namespace af::analysis {

nlohmann::json reportJson(const VesselAnalysis& analysis);
// Written atomically (io/output_file.h).
Status writeReport(const VesselAnalysis& analysis, const std::string& path);

}  // namespace af::analysis

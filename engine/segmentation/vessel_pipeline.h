// The vessel segmentation of seed 000 section 3.1 end to end: thresholds (automatic or given),
// hysteresis with connectivity, then the mesh at the lower threshold on the intensity volume
// masked by the hysteresis labels, then optional Taubin smoothing and decimation.
//
// Why the intensity volume and not the label map: interpolating the real partial-volume values
// puts the surface at the vessel wall with sub-voxel accuracy (a smoothed binary map would
// shift thin vessels and lose their calibre), and the mask restricts it to exactly the
// voxels the hysteresis kept, so the mesh encloses the labelled voxels and nothing else
// (bone or noise above the lower threshold but not connected to a vessel stays outside).
//
// Where the wall is (issue 14): with automatic thresholds the mesh is the 0.5 iso-surface of the
// half-maximum field (segmentation/half_maximum.h: half-way between the lumen mode and the
// local background), kept in the result for the vessel analysis; the lower threshold only
// selects the voxels, and the mesh's mask is the labels grown by one voxel, so that the wall
// may lie just outside the selected voxels (bone beside a vessel stays out: measured against
// its own local background it is far below the wall level). With both thresholds given there is no lumen mode to take half of, and
// the mesh is drawn at the lower threshold, as the user asked.
#pragma once

#include <optional>

#include "core/input_range.h"
#include "core/mesh.h"
#include "core/volume.h"
#include "segmentation/half_maximum.h"
#include "segmentation/hysteresis.h"
#include "segmentation/thresholds.h"

namespace af::seg {

// The ranges of the counts a user gives (docs/INPUT_RANGES.md; `segment --min-component`,
// `--smooth`, `--max-triangles`), checked by the command line where it parses them and by
// segmentVessels.
inline constexpr InputRange kMinComponentVoxelsRange{0.0, double(kMaxVolumeVoxels), "voxels",
                                                     "0: keep every component; none is larger than the largest "
                                                     "volume, 2^31 voxels",
                                                     true};
inline constexpr InputRange kSmoothIterationsRange{0.0, 1000.0, "",
                                                   "Taubin lambda/mu pairs, each a pass over the whole mesh; a few "
                                                   "dozen already smooth the voxel steps away",
                                                   true};
inline constexpr InputRange kMaxTrianglesRange{0.0, 1431655765.0, "triangles",
                                               "0: no decimation; a mesh's 32-bit indices hold at most 2^32 / 3 "
                                               "triangles",
                                               true};

struct VesselSegmentationOptions {
  std::optional<double> lower, upper;  // overrides of the automatic thresholds (either or both)
  ThresholdOptions thresholds;
  Connectivity connectivity = Connectivity::Corners26;
  int64_t minComponentVoxels = 0;
  bool buildMesh = true;
  bool computeNormals = true;
  int smoothIterations = 0;            // Taubin lambda/mu pairs; 0: none
  int64_t maxTriangles = 0;            // decimation budget; 0: none
  bool halfMaximumWall = true;         // false: the mesh at the lower threshold, as before issue 14
  HalfMaximumOptions halfMaximum;
  int threads = 0;
};

struct VesselSegmentation {
  double lower = 0.0, upper = 0.0;
  bool automaticLower = false, automaticUpper = false;
  std::optional<VesselThresholds> automatic;  // when either threshold was automatic
  HysteresisResult hysteresis;
  bool wallAtHalfMaximum = false;
  bool uniformBackground = false;      // the field is the volume rescaled (half_maximum.h)
  Volume wallField;                    // the half-maximum field when wallAtHalfMaximum (else empty): Float32, or
                                       // the volume's own type rescaled when its background is uniform
  Mesh mesh;
  double backgroundMs = 0.0, thresholdsMs = 0.0, hysteresisMs = 0.0, meshMs = 0.0, smoothMs = 0.0, decimateMs = 0.0, totalMs = 0.0;
};

// Errors: empty or constant volume, no vessels (no contrast mode, or no voxel at or above the
// upper threshold), thresholds in the wrong order, bad options. No mesh is produced on error.
Result<VesselSegmentation> segmentVessels(const Volume& volume, const VesselSegmentationOptions& options);

}  // namespace af::seg

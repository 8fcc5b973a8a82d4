// A 3DRA-like vessel-only volume from an angiography phantom (issue 15's benchmark case): the
// contrast-filled vessels and nothing else, in a small field of view, the way a 3DRA
// reconstruction or a time-of-flight MR angiogram with its background masked to zero looks.
// Voxels within one voxel of the phantom's ground-truth vessel mask keep their value (the
// vessel's partial-volume edge included), every other voxel is 0; the grid is the cube of
// fieldOfViewMm (rounded to whole voxels) of the phantom's grid centred on the vessel voxels'
// centroid, placed where it was (world coordinates unchanged: the ground truth still holds).
#pragma once

#include "core/result.h"
#include "sim/phantom.h"

namespace af::sim {

Result<Volume> vesselOnlyVolume(const Phantom& angio, double fieldOfViewMm = 100.0);

}  // namespace af::sim

// Hysteresis segmentation: voxels at or above `upper` are vessel, below `lower` background, and
// those in between vessel only when connected (6, 18 or 26 neighbours) to a vessel voxel through
// voxels at or above `lower`. Optionally, components smaller than minComponentVoxels are removed.
// Classification runs in parallel; the flood from the seeds is a breadth-first fill over a byte
// state map. The result is a set, so it does not depend on the thread count or visiting order.
#pragma once

#include <cstdint>

#include "core/volume.h"
#include "segmentation/connected_components.h"

namespace af::seg {

struct HysteresisOptions {
  double lower = 0.0, upper = 0.0;  // physical units, lower <= upper
  Connectivity connectivity = Connectivity::Corners26;
  int64_t minComponentVoxels = 0;   // 0: keep every component
  int threads = 0;
};

struct HysteresisResult {
  Volume labels;                    // uint8 on the input grid: 1 vessel, 0 background
  int64_t vesselVoxels = 0;
  int64_t seedVoxels = 0;           // at or above upper
  int64_t candidateVoxels = 0;      // in [lower, upper)
  int64_t components = -1;          // counted when minComponentVoxels > 0 (after removal), else -1
  int64_t removedComponents = 0, removedVoxels = 0;
};

// Errors: empty volume, thresholds not finite or in the wrong order, negative minimum size.
// No voxel at or above `upper` is not an error here: the result is empty (vesselVoxels == 0).
Result<HysteresisResult> hysteresisSegment(const Volume& volume, const HysteresisOptions& options);

}  // namespace af::seg

// Diameters in the plane normal to the centreline, from the wall (the 0.5 iso-surface of the
// half-maximum field, segmentation/half_maximum.h), sub-voxel, with the point spread's bias
// removed.
//
// At each centreline point: the tangent from the neighbouring points (after a light [1 2 1]
// smoothing of the voxel-centre path), `rays` rays in the normal plane, each sampled by
// trilinear interpolation every stepVoxels voxels; the wall crossing on each ray is
// interpolated linearly between the samples around the 0.5 level. Opposite rays give a
// diameter; the point moves to the mean mid-point of its diameters (re-centring, twice; branch
// points stay where they are so the segments meeting there keep sharing them; tree ends move,
// and their node with them). Per point: min and max over
// the diameters, and the mean over those within 0.5-1.5 times their median (rays that leave
// through a branch opening are not the lumen's calibre).
//
// The blur correction (blurred_disk.h): the point spread sigma is estimated over all points
// whose lumen reaches >= 90 % contrast, from the measured edge width (the 25 % and 75 %
// crossings against the 50 % one: the table gives R / sigma, then sigma, less the width that
// trilinear sampling adds, h^2 / 6 along the ray), as the median. Each
// point's wall radius r50 is then mapped to the disk radius R whose profile, blurred by the
// point spread and the sampling together, crosses 50 % at r50, and its diameters are scaled
// by R / r50. A vessel whose centre stays below 50 %
// has no wall: its radius comes from its centre contrast p0 = 1 - exp(-R^2 / 2 sigma^2).
// Segments are independent work items; sigma is a median over points in segment order: the
// result does not depend on the thread count.
#pragma once

#include <vector>

#include "analysis/centreline_graph.h"
#include "core/result.h"
#include "core/volume.h"

namespace af::analysis {

struct CrossSectionOptions {
  int rays = 16;                 // even, >= 8
  double stepVoxels = 0.2;
  double maxRadiusMm = 25.0;
  bool correctBlur = true;
  int threads = 0;
};

struct CrossSection {
  bool wallFound = false;        // the centre is above the 0.5 level and >= 2 rays met the wall
  double peak = 0.0;             // field value at the centre (1 = full lumen contrast)
  double wallRadiusMm = 0.0;     // mean r50 over the rays, as measured (before the blur correction)
  double meanDiameterMm = 0.0, minDiameterMm = 0.0, maxDiameterMm = 0.0;  // corrected
};

struct VesselMeasures {
  std::vector<std::vector<CrossSection>> segments;  // parallel to graph.segments and their points
  double psfSigmaMm = 0.0;       // estimated point spread (0: not estimated, no correction)
  int psfSamples = 0;
};

// field: the half-maximum field (any voxel type, analysis/field_sampler.h). Re-centres graph's interior points and replaces every
// radiusMm with half the corrected mean diameter. Errors: not a float field, bad options.
Result<VesselMeasures> measureCrossSections(const Volume& field, CentrelineGraph& graph,
                                            const CrossSectionOptions& options = {});

}  // namespace af::analysis

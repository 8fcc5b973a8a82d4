// Thin vessels for the centreline graph (issue 14): the voxels of vessels that the selection
// threshold misses in places, added to the selection's labels by a ridge criterion.
//
// Why: a tube of radius r voxels blurred by a Gaussian of sigma s voxels peaks at only
// 1 - exp(-r^2 / 2 s^2) of the contrast (r = 0.8, s = 1: 27 %), below the selection threshold
// (30 % of the contrast, or higher where a bone guard raises it: 58 % on the seeded 3DRA
// phantom), and a vessel of one or two voxels' width whose axis runs between voxel centres
// dips below it wherever it does: its labels break into pieces too small for a centreline.
// Yet such a vessel stands many noise sigmas above its background.
//
// The criterion, on the wall field f (segmentation/half_maximum.h: 0 at the local background,
// 1 at full lumen contrast) smoothed by the 3x3x3 binomial kernel ([1 2 1] / 4 per axis), R:
//  1. significance: R > max(median + noiseSigmas * sigma, minContrast), the median and sigma
//     (1.4826 x the median absolute deviation) of R over a regular sample of unlabelled voxels
//     with |f| < 0.25: the noise of the smoothed field as this volume shows it (correlated
//     noise included, which a neighbour-difference estimate would miss). The floor keeps out
//     faint structure where the noise is tiny or zero (a background-subtracted volume, as
//     avm_angio, whose background is exactly 0): 10 % of the contrast is about what a vessel of
//     one voxel's diameter shows at a point spread of one voxel (12 % peak, 8 % smoothed); the
//     0.8-voxel-radius tube at that point spread reaches R = 0.16-0.18;
//  2. a line ridge: the eigenvalues l1 >= l2 >= l3 of R's Hessian (central differences) have
//     l3 < 0 and l2 <= tubeRatio * l3, two curvatures across a tube (0.35: the seeded
//     phantom's thin tubes, sampled obliquely, show ratios down to 0.45). The partial-volume
//     halo of a large vessel has at most one (around its circumference, l2 ~ 0 along its
//     axis), a plate (the skull) one. And l1 <= axisRatio * -l3: the foot of a large vessel's
//     end cap curves two ways around it too, but far more strongly up towards the lumen (at
//     0.5 the junction of the 0.8-voxel branch with its trunk fails, and the branch with it);
//  3. the core: a maximum across the tube (the plane normal to l1's eigenvector), compared
//     with the trilinear field one voxel away in four directions either side, so that two
//     thin vessels side by side stay two lines, not one broad blob;
//  4. hysteresis: only ridge voxels 26-connected to the labels through ridge voxels are added,
//     so an isolated noise ridge in the background never is.
// The wall, the mesh and the aneurysm sacs stay on the selection's labels: only the centreline
// graph reads these. Candidates are tested in waves outwards from the labels, each wave in
// parallel; the test is a pure function of the voxel, so the result is a set, identical for
// any thread count.
#pragma once

#include <cstdint>

#include "core/result.h"
#include "core/volume.h"

namespace af::analysis {

struct ThinVesselOptions {
  double noiseSigmas = 6.0;  // significance of the smoothed field above the background
  double minContrast = 0.1;  // and at least this share of the lumen contrast
  double tubeRatio = 0.35;   // the middle Hessian eigenvalue at most this share of the lowest
  double axisRatio = 1.0;    // the highest at most this share of minus the lowest
  int threads = 0;
};

struct ThinVessels {
  Volume labels;             // uint8 on the field's grid: 1 the selection's labels and the added voxels
  int64_t addedVoxels = 0;
  int64_t testedVoxels = 0;  // candidates the ridge test ran on
  double noiseSigma = 0.0;   // of the smoothed field, in contrast units (1 = lumen)
  double threshold = 0.0;    // the smoothed field an added voxel exceeds
};

// field: the wall field (any voxel type, analysis/field_sampler.h); labels: uint8 on its grid.
// Errors: grids that differ, labels not uint8, an empty volume, bad options.
Result<ThinVessels> addThinVessels(const Volume& field, const Volume& labels, const ThinVesselOptions& options = {});

}  // namespace af::analysis

// Stenoses along a centreline segment, NASCET-style: degree = 100 (1 - d_min / d_ref) in % of
// diameter, d_min the narrowest (minimum) lumen diameter at the throat and d_ref the healthy
// diameter on either side of it.
//
// Along the segment, the corrected mean diameter (cross_section.h) is smoothed over about one
// healthy radius. The healthy diameter is the median of the segment's mean diameters; points
// below (1 - minDegree) of it, grouped into runs, are candidate lesions. For each: the proximal
// reference is the median mean diameter over referenceLengthFactor x d_healthy before the run
// (beyond a gap of half a healthy diameter), the distal one the same after it; d_ref is their
// mean, or the one that exists at a segment end. The throat is the point of smallest minimum
// diameter in the run; a lesion below minDegreePercent is dropped. Length: the arc length over
// which the mean diameter is below d_ref by more than half the throat's narrowing (full width
// at half depth). Points near the segment's ends (one healthy diameter) are not throats: the
// normal plane of a bifurcation is not a lumen cross-section.
//
// Below the resolution: a lesion's degree is a ratio of two diameters, and diameters are
// measured within 5 % from 2 voxels up (the tree phantoms' 2-voxel branch +1.7 %) where the
// lumen is wider than the point spread's full width at half maximum (2.355 sigma). Below
// either they are not: a narrower vessel never reaches half contrast, its diameter comes from
// its centre contrast (cross_section.h), and curved tubes of 1.0-1.6 mm at 0.25 mm voxels (4-6
// voxels) under a point spread whose FWHM exceeds their diameter measured 8-17 % small; a
// vessel of 1-2 voxels' width reads differently along it with where its axis falls between
// voxel centres and with the noise, which looks like narrowing: on the seeded 3DRA phantom,
// which has no stenosis, 30 of the 32 lesions found outside the nidus and the sac lie on its
// branches of 1.2-1.7 voxels, with references of 1.3-1.9 voxels. So a lesion whose reference
// diameter is under the resolution, the larger of minResolvedDiameterVoxels voxels and the
// point spread's FWHM (when it was estimated), is kept but flagged belowResolution: the
// narrowing is there to be looked at, its degree is no measurement. The voxel is the grid's
// size in the throat's normal plane: the root mean square, over the plane's directions u, of
// the voxel's extent along u, sqrt(sum_a h_a^2 (1 - t_a^2) / 2) for the unit tangent t in voxel
// axes (h on an isotropic grid). On the phantom (0.8 mm voxels, sigma 0.27 mm) the voxels
// decide, 1.6 mm; on avm_angio (0.55 x 0.55 x 1 mm: 1.1 mm across the slices, 1.6 mm within
// one) the point spread does, sigma 0.89 mm, FWHM 2.09 mm.
#pragma once

#include <vector>

#include "analysis/centreline_graph.h"
#include "analysis/cross_section.h"

namespace af::analysis {

struct StenosisOptions {
  double minDegreePercent = 20.0;
  double referenceLengthFactor = 2.0;
  double minResolvedDiameterVoxels = 2.0;  // with the point spread's FWHM, the resolution (above)
};

struct Stenosis {
  int segment = 0;
  int throatIndex = 0;           // point index in the segment
  double degreePercent = 0.0;
  double lengthMm = 0.0;
  Vec3 locationMm{0.0};
  double minDiameterMm = 0.0, referenceDiameterMm = 0.0;
  double voxelMm = 0.0;          // the grid's size in the throat's normal plane
  double resolutionMm = 0.0;     // max(minResolvedDiameterVoxels * voxelMm, 2.355 * the point spread's sigma)
  bool belowResolution = false;  // referenceDiameterMm < resolutionMm
};

// worldFromVoxel: the grid the diameters were measured on (its columns give the voxel axes and
// spacings).
std::vector<Stenosis> findStenoses(const CentrelineGraph& graph, const VesselMeasures& measures, const Mat4& worldFromVoxel,
                                   const StenosisOptions& options = {});

// The grid's size (mm) in the plane normal to tangentMm (world), as defined above.
double voxelSizeInNormalPlaneMm(const Mat4& worldFromVoxel, const Vec3& tangent);

}  // namespace af::analysis

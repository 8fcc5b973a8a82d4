// Closed-form test phantoms for the vessel analysis: tubes (polylines with a radius at each
// point, the lumen being the union of the swept spheres), spheres, a uniform background and
// lumen value, a Gaussian point spread and Gaussian noise, on an axis-aligned float grid.
//
// How the image is formed: each voxel's coverage by the lumen (the share of 4^3 sub-voxel
// points inside: the voxel's box filter), blurred by a separable Gaussian of psfSigmaVoxels,
// then noise. (A radial ramp of the signed distance, tried first, is not a blur: it adds
// h^2 / 12 to a disk's area without moving its edge inwards, 4 % of diameter for a 2-voxel
// vessel.) The ground truth is the geometry itself (radii, centrelines,
// analytic volumes), never a measurement of the image.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "core/volume.h"

namespace af::test {

struct TubeSpec {
  std::vector<Vec3> pointsMm;  // polyline, consecutive points close compared with the radius
  std::vector<double> radiiMm; // one per point, linear in between
};

struct SphereSpec {
  Vec3 centerMm{0.0};
  double radiusMm = 1.0;
};

struct TubePhantomSpec {
  Dims3 dims{64, 64, 64};
  double spacingMm = 0.5;          // isotropic; voxel (0,0,0) at the origin
  double background = 100.0, lumen = 1100.0;
  double psfSigmaVoxels = 0.0;     // Gaussian point spread (0: only the one-voxel ramp)
  double noiseSigma = 0.0;         // physical units
  uint64_t seed = 1;
  std::vector<TubeSpec> tubes;
  std::vector<SphereSpec> spheres;
};

// Float32 volume, worldFromVoxel = diag(spacing), origin 0.
Volume makeTubePhantom(const TubePhantomSpec& spec);

// Points of a straight or curved tube: an arc of `radiusOfCurvatureMm` (0: straight) from
// `startMm` along `directionMm` bending towards `bendTowards`, sampled every stepMm.
std::vector<Vec3> arcPolyline(const Vec3& startMm, const Vec3& direction, const Vec3& bendTowards,
                              double lengthMm, double radiusOfCurvatureMm, double stepMm);

// The diameter phantom of the tests and the benchmark: a trunk of radius 4 mm along x with five
// side branches (2, 1, 0.75, 0.5, 0.4 mm) leaving it along +y, straight or bending along +x with
// a 20 mm radius of curvature; 0.5 mm voxels, lumen contrast 1000, noise 30 (3 %).
struct TreePhantom {
  TubePhantomSpec spec;
  std::vector<Vec3> trunk;
  std::vector<std::vector<Vec3>> branches;
  std::vector<double> branchRadiiMm;
  double trunkRadiusMm = 4.0;
  double trunkY = 9.0;
};
TreePhantom diameterTreePhantom(bool curved, double psfSigmaVoxels, uint64_t seed);
// Whether a point (near branch b's axis) is far enough from the trunk and the branch's free
// end for its normal plane to cut only that branch (b = -1: the trunk, away from its ends and
// the branch openings).
bool diameterSamplePoint(const TreePhantom& t, int b, const Vec3& p);

// Distance from p to the polyline (its segments).
double distanceToPolyline(const std::vector<Vec3>& polyline, const Vec3& p);

}  // namespace af::test

// The coarse global search that runs before the local optimiser (issue 15). MI of a small,
// mostly empty volume against a whole head has local maxima a few degrees apart, so where
// Powell ends depends on where it starts: a start 20 degrees away was a lottery. The search
// scores a grid of poses around each start over the capture range on the coarsest pyramid
// level (cheap: a few thousand samples per pose), then the caller runs the local optimiser from
// the best few distinct ones and keeps the best optimum. The other optima are evidence for the
// verdict (verdict.h): a runner-up that scores almost as well far from the winner means the
// metric cannot tell the two apart.
//
// Grid around a centre pose: rotation vectors with components in {-a, 0, +a} (27, the corners
// at sqrt(3) a) times translations 0 and +-b along each axis (7), a = 0.6 rotationDeg and
// b = 0.6 translationMm, so the grid's outer poses reach the capture range and every pose
// inside it is within about half a grid step of one of them.
#pragma once

#include <vector>

#include "core/math.h"
#include "registration/rigid_parameters.h"

namespace af::registration {

struct SearchPose {
  Mat4 movingFromFixed = Mat4(1.0);
  double value = 0.0;   // the metric (higher is better); -inf when it could not be computed
  bool valid = false;
};

// The grid poses around `centre` (the first is the centre itself); rotations are about
// param.centerMm, the fixed-volume centre.
std::vector<Mat4> searchGrid(const Mat4& centre, const RigidParametrization& param, double rotationDeg,
                             double translationMm);

// Mean distance (mm) between where two transforms put the points (the pose difference seen at
// the anatomy, the same measure as the target registration error).
double poseDistanceMm(const Mat4& a, const Mat4& b, const std::vector<Vec3>& points);

// Up to `count` valid poses, best first, each at least minDistanceMm (poseDistanceMm) from
// those already taken.
std::vector<SearchPose> bestDistinct(std::vector<SearchPose> poses, int count, double minDistanceMm,
                                     const std::vector<Vec3>& points);

// Whether `result` lies well beyond the searched region around `centre` (rotation more than
// rotationDeg + 10 degrees or translation of the rotation centre more than translationMm + 25 mm
// away): the optimiser ran far from everything the search looked at (a run-away into a sliver
// of overlap, say). The margins let a start a little beyond the range (the CT phantom's
// 25 degrees / 35 mm) come back without being flagged.
bool beyondSearchRegion(const Mat4& result, const Mat4& centre, const Vec3& rotationCentreMm, double rotationDeg,
                        double translationMm);

}  // namespace af::registration

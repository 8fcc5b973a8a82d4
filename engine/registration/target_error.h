// Target registration error: how far an estimated movingFromFixed puts points of the fixed
// volume from where the true transform puts them. The points are a regular grid inside the
// ellipsoid inscribed in the fixed grid's bounding box shrunk to 80% (inside the head for the
// phantoms and brain MR, away from empty corners that a rigid error would exaggerate).
#pragma once

#include <vector>

#include "core/volume.h"

namespace af::registration {

std::vector<Vec3> targetPointsInFixed(const Volume& fixed, int pointsPerAxis = 10);

struct TargetError {
  double meanMm = 0.0, maxMm = 0.0;
  int points = 0;
};
TargetError targetRegistrationError(const Mat4& estimateMovingFromFixed, const Mat4& trueMovingFromFixed,
                                    const std::vector<Vec3>& fixedPoints);

}  // namespace af::registration

#include "registration/rigid_parameters.h"

#include <algorithm>
#include <cmath>

namespace af::registration {

Mat4 RigidParametrization::movingFromFixed(const RigidParameters& p) const {
  const Vec3 rotation = Vec3(p[0], p[1], p[2]) / radiusMm;
  const Mat4 rotate = rigidFromRotationVector(rotation, Vec3(0.0));
  const Mat4 update = glm::translate(Mat4(1.0), Vec3(p[3], p[4], p[5]) + centerMm) * rotate *
                      glm::translate(Mat4(1.0), -centerMm);
  return base * update;
}

double rotationAngleDeg(const Mat4& m) {
  const double trace = m[0][0] + m[1][1] + m[2][2];
  return radToDeg(std::acos(std::clamp((trace - 1.0) / 2.0, -1.0, 1.0)));
}

}  // namespace af::registration

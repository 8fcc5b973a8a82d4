// The six optimisation parameters of a rigid update, scaled so that one unit moves some point
// of the volume by about 1 mm: the optimizer's tolerances and step sizes are then in mm for
// rotations and translations alike.
//
//   movingFromFixed(p) = base * T(p.t) * C * R(p.r / radiusMm) * C^-1
//
// R is a rotation vector (axis * angle) about the fixed-volume centre C, so a parameter unit of
// rotation moves points at radiusMm from C by ~1 mm. The update is composed with the current
// estimate (base), and base is re-set to the result at each pyramid level: the parameters stay
// near zero, where the rotation-vector parametrisation is smooth and free of gimbal lock
// (it is singular only at 180 degrees).
#pragma once

#include <array>

#include "core/math.h"

namespace af::registration {

using RigidParameters = std::array<double, 6>;  // rotation (mm at radius) x y z, translation mm x y z

struct RigidParametrization {
  Mat4 base = Mat4(1.0);     // current movingFromFixed estimate
  Vec3 centerMm{0.0};        // rotation centre in the fixed world
  double radiusMm = 100.0;   // rotation scaling: unit = 1 mm at this distance from the centre

  Mat4 movingFromFixed(const RigidParameters& p) const;
};

// Rotation angle (degrees) and translation length (mm) of a rigid transform, for reports.
double rotationAngleDeg(const Mat4& rigid);

}  // namespace af::registration

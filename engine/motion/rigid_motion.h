// The rigid motion of the patient between the registration and a fluoroscopy frame, as the
// motion check parametrises it: a point the registered 3-D data place at X now lies at
// patientMotion * X (both in the C-arm's world, patient RAS mm). The correction that makes the
// overlay follow the patient is its inverse read as a T.json movingFromFixed: fixed = the C-arm
// world now, moving = the registered volume's world (io/transform_json.h).
//
// Six parameters p = (rotation vector in degrees, translation in mm) about a centre C:
//     M(p) = T(C + t) * R(omega) * T(-C)
// expressed either in world axes or in the axes of one view (u along a detector row, v down the
// columns, w from the source to the detector) about that view's isocentre. For small p the
// displacement is omega x (X - C) + t; viewFromWorldParameters is that linear map between the
// world and a view's parameters, the chain rule that lets one view's image derivatives, taken
// in its own axes, be stacked with another view's.
#pragma once

#include <array>

#include "core/math.h"
#include "geometry/carm_geometry.h"

namespace af::motion {

using MotionParameters = std::array<double, 6>;  // rx ry rz (deg), tx ty tz (mm)

struct MotionFrame {
  Vec3 centreMm{0.0};
  Mat3 axes{1.0};  // columns: the frame's x, y, z axes in world coordinates
};
MotionFrame worldFrame(const Vec3& centreMm);
MotionFrame viewFrame(const geometry::CarmGeometry& geometry);  // u, v, w about the isocentre

Mat4 motionFromParameters(const MotionParameters& p, const MotionFrame& frame);
// The inverse of motionFromParameters for a rigid transform (rotation below 180 degrees).
MotionParameters parametersFromMotion(const Mat4& motion, const MotionFrame& frame);

// 6 x 6, row-major: viewParameters = A * worldParameters, to first order.
using ParameterMap = std::array<std::array<double, 6>, 6>;
ParameterMap viewFromWorldParameters(const MotionFrame& view, const MotionFrame& world);

// Rotation angle (degrees) and translation (mm) of a rigid transform.
double rotationDeg(const Mat4& rigid);
double translationMm(const Mat4& rigid);

}  // namespace af::motion

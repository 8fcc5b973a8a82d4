#include "motion/rigid_motion.h"

#include <algorithm>
#include <cmath>

namespace af::motion {

MotionFrame worldFrame(const Vec3& centreMm) { return {centreMm, Mat3(1.0)}; }

MotionFrame viewFrame(const geometry::CarmGeometry& g) {
  MotionFrame f;
  f.centreMm = g.isocenterWorld;
  f.axes = Mat3(g.detectorUWorld, g.detectorVWorld, -g.detectorNormalWorld);
  return f;
}

Mat4 motionFromParameters(const MotionParameters& p, const MotionFrame& frame) {
  const Vec3 omegaRad = frame.axes * Vec3(degToRad(p[0]), degToRad(p[1]), degToRad(p[2]));
  const Vec3 t = frame.axes * Vec3(p[3], p[4], p[5]);
  return glm::translate(Mat4(1.0), frame.centreMm + t) * rigidFromRotationVector(omegaRad, Vec3(0.0)) *
         glm::translate(Mat4(1.0), -frame.centreMm);
}

MotionParameters parametersFromMotion(const Mat4& m, const MotionFrame& frame) {
  // Rotation vector from the rotation part: angle from the trace, axis from the skew part
  // (the symmetric part's dominant column near 180 degrees, where the skew part vanishes).
  const Mat3 r(m);
  const double angle = std::acos(std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0, -1.0, 1.0));
  Vec3 axis(r[1][2] - r[2][1], r[2][0] - r[0][2], r[0][1] - r[1][0]);
  Vec3 omega(0.0);
  if (angle > 1e-12) {
    if (glm::length(axis) > 1e-9) omega = glm::normalize(axis) * angle;
    else {
      const Mat3 s = 0.5 * (r + Mat3(1.0));
      int best = 0;
      for (int c = 1; c < 3; ++c)
        if (s[c][c] > s[best][best]) best = c;
      omega = glm::normalize(s[best]) * angle;
    }
  }
  const Vec3 t = transformPoint(m, frame.centreMm) - frame.centreMm;
  const Vec3 omegaLocal = glm::transpose(frame.axes) * omega, tLocal = glm::transpose(frame.axes) * t;
  return {radToDeg(omegaLocal.x), radToDeg(omegaLocal.y), radToDeg(omegaLocal.z), tLocal.x, tLocal.y, tLocal.z};
}

ParameterMap viewFromWorldParameters(const MotionFrame& view, const MotionFrame& world) {
  // World displacement: omega x (X - Cw) + t = omega x (X - Cv) + (t + omega x (Cv - Cw)), with
  // omega = Rw * omegaW (rad) and t = Rw * tW; the view's parameters are Rv^T of each part.
  const Mat3 rvT = glm::transpose(view.axes);
  const Mat3 rotate = rvT * world.axes;
  const Vec3 a = view.centreMm - world.centreMm;
  // omega x a = -[a]x omega; glm matrices are column-major: m[col][row].
  Mat3 aCross(0.0);
  aCross[1][0] = -a.z, aCross[2][0] = a.y, aCross[0][1] = a.z, aCross[2][1] = -a.x, aCross[0][2] = -a.y,
  aCross[1][2] = a.x;
  const Mat3 rotationToTranslation = rvT * (-aCross) * world.axes * degToRad(1.0);
  ParameterMap m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      m[r][c] = rotate[c][r];
      m[r + 3][c + 3] = rotate[c][r];
      m[r + 3][c] = rotationToTranslation[c][r];
    }
  return m;
}

double rotationDeg(const Mat4& m) {
  const double trace = m[0][0] + m[1][1] + m[2][2];
  return radToDeg(std::acos(std::clamp((trace - 1.0) / 2.0, -1.0, 1.0)));
}

double translationMm(const Mat4& m) { return glm::length(Vec3(m[3])); }

}  // namespace af::motion

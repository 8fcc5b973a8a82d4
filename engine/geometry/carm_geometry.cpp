#include "geometry/carm_geometry.h"

#include <cmath>
#include <cstdio>

#include "geometry/sincos_deg.h"

namespace af::geometry {
namespace {

// Rotation matrix columns of exp([w]) for a small rotation vector w (radians), by Rodrigues
// R = I + a K + b K^2 with K^2 = w w^T - |w|^2 I, a = sin t / t, b = (1 - cos t) / t^2 as series
// in t^2 = |w|^2: no sqrt, no sin/cos, and exact at w = 0. |w| <= 10 deg (calibration.h) keeps
// the truncation error below 1e-19.
void smallRotation(const Vec3& w, Vec3& c0, Vec3& c1, Vec3& c2) {
  // Estrin's scheme (pairs of terms in t2, powers of t4) halves the dependency chain of the series.
  const double t2 = glm::dot(w, w), t4 = t2 * t2;
  const double a = (1.0 - t2 * (1.0 / 6)) + t4 * ((1.0 / 120 - t2 * (1.0 / 5040)) +
                   t4 * (1.0 / 362880 - t2 * (1.0 / 39916800)));
  const double b = (0.5 - t2 * (1.0 / 24)) + t4 * ((1.0 / 720 - t2 * (1.0 / 40320)) +
                   t4 * (1.0 / 3628800 - t2 * (1.0 / 479001600)));
  const double d = 1.0 - b * t2;
  c0 = Vec3(d + b * w.x * w.x, a * w.z + b * w.x * w.y, -a * w.y + b * w.x * w.z);
  c1 = Vec3(-a * w.z + b * w.y * w.x, d + b * w.y * w.y, a * w.x + b * w.y * w.z);
  c2 = Vec3(a * w.y + b * w.z * w.x, -a * w.x + b * w.z * w.y, d + b * w.z * w.z);
}

// glm stores columns; the model is written in rows.
Mat4 fromRows(const Vec4& r0, const Vec4& r1, const Vec4& r2, const Vec4& r3) {
  return Mat4(Vec4(r0.x, r1.x, r2.x, r3.x), Vec4(r0.y, r1.y, r2.y, r3.y), Vec4(r0.z, r1.z, r2.z, r3.z),
              Vec4(r0.w, r1.w, r2.w, r3.w));
}

Error degenerate(const char* what) {
  return makeError(ErrorCode::NumericalFailure, std::string("calibrated C-arm geometry: ") + what);
}

}  // namespace

Status updateCarmGeometry(const CarmPose& pose, const CalibrationTable* calibration, CarmGeometry& g) {
  if (!carmPoseWithinLimits(pose)) AF_TRY(validateCarmPose(pose));
  const SinCos a = sinCosDeg(pose.primaryDeg);
  const SinCos b = sinCosDeg(pose.secondaryDeg);
  const SinCos dr = sinCosDeg(pose.detectorRotationDeg);

  // Columns of R = Rz(primary) Rx(secondary), closed form.
  const Vec3 rx(a.cos, a.sin, 0.0);
  const Vec3 ry(-a.sin * b.cos, a.cos * b.cos, b.sin);
  const Vec3 rz(a.sin * b.sin, -a.cos * b.sin, b.cos);

  // Columns of A = R Q and the offsets in world axes.
  Vec3 ax = rx, ay = ry, az = rz;
  Vec3 sourceShift(0.0), detectorShift(0.0);
  if (calibration) {
    const CalibrationDeviation dev = calibration->interpolate(pose.primaryDeg, pose.secondaryDeg);
    Vec3 q0, q1, q2;
    smallRotation(dev.rotationDeg * (kPi / 180.0), q0, q1, q2);
    ax = q0.x * rx + q0.y * ry + q0.z * rz;
    ay = q1.x * rx + q1.y * ry + q1.z * rz;
    az = q2.x * rx + q2.y * ry + q2.z * rz;
    sourceShift = dev.sourceOffsetMm.x * rx + dev.sourceOffsetMm.y * ry + dev.sourceOffsetMm.z * rz;
    detectorShift = dev.detectorOffsetMm.x * rx + dev.detectorOffsetMm.y * ry + dev.detectorOffsetMm.z * rz;
  }
  // [u v n] = A Dr B0 with Dr B0 = [(-c, 0, s), (-s, 0, -c), (0, -1, 0)].
  const Vec3 u = -dr.cos * ax + dr.sin * az;
  const Vec3 v = -dr.sin * ax - dr.cos * az;
  const Vec3 n = -ay;

  const Vec3 iso = pose.isocenterMm - pose.tableOffsetMm;
  const Vec3 source = iso - pose.sodMm * ay + sourceShift;
  const Vec3 detector = iso + (pose.sidMm - pose.sodMm) * ay - pose.principalPointOffsetMm.x * u -
                        pose.principalPointOffsetMm.y * v + detectorShift;

  const Vec3 toSource = source - detector;
  const double f = glm::dot(toSource, n);
  const double px = glm::dot(toSource, u), py = glm::dot(toSource, v);
  const double isoDepth = glm::dot(source - iso, n);
  if (calibration) {
    // Only reachable through large deviations: the pose itself guarantees 0 < SOD < SID.
    if (!(f > 0.0)) return degenerate("the source is not in front of the detector");
    if (!(isoDepth > 0.0 && isoDepth < f)) return degenerate("the isocenter is not between source and detector");
  }

  // View rows: (axis, -axis . D); depth row: (-n, n . S), the distance from the source plane.
  const Vec4 rowU(u, -glm::dot(u, detector));
  const Vec4 rowV(v, -glm::dot(v, detector));
  const Vec4 rowN(n, -glm::dot(n, detector));
  const Vec4 rowDepth(-n, glm::dot(n, source));
  const Vec4 row3(0.0, 0.0, 0.0, 1.0);
  g.detectorFromWorld = fromRows(rowU, rowV, rowN, row3);
  g.projection = fromRows(Vec4(f, 0.0, -px, 0.0), Vec4(0.0, f, -py, 0.0), Vec4(0.0, 0.0, 1.0, 0.0),
                          Vec4(0.0, 0.0, -1.0, f));
  const double cx = 0.5 * (pose.detectorWidthPx - 1), cy = 0.5 * (pose.detectorHeightPx - 1);
  const double invPitchU = 1.0 / pose.pixelPitchMm.x, invPitchV = 1.0 / pose.pixelPitchMm.y;
  g.pixelFromProjected = fromRows(Vec4(invPitchU, 0.0, 0.0, cx), Vec4(0.0, invPitchV, 0.0, cy),
                                  Vec4(0.0, 0.0, 1.0, 0.0), row3);

  // Rows of projection * view, written out instead of two general 4x4 products.
  const Vec4 projX = f * rowU - px * rowN;
  const Vec4 projY = f * rowV - py * rowN;
  g.pixelFromWorld = fromRows(projX * invPitchU + cx * rowDepth, projY * invPitchV + cy * rowDepth, rowN, rowDepth);

  const double nearMm = pose.clipNearMm, farMm = pose.clipFarMm;
  const double kz = farMm / (farMm - nearMm);
  g.clipFromWorld = fromRows(projX * (2.0 * invPitchU / pose.detectorWidthPx),
                             projY * (2.0 * invPitchV / pose.detectorHeightPx),
                             kz * (rowDepth - Vec4(0.0, 0.0, 0.0, nearMm)), rowDepth);

  g.sourceWorld = source;
  g.detectorCenterWorld = detector;
  g.detectorUWorld = u;
  g.detectorVWorld = v;
  g.detectorNormalWorld = n;
  g.isocenterWorld = iso;
  g.focalLengthMm = f;
  g.principalPointMm = Vec2(px, py);
  g.pixelPitchMm = pose.pixelPitchMm;
  g.widthPx = pose.detectorWidthPx;
  g.heightPx = pose.detectorHeightPx;
  g.magnificationAtIsocenter = f / isoDepth;
  g.calibrated = calibration != nullptr;
  // A pose of finite values can still overflow here (SID 1e308 mm: f times the detector
  // position is inf): check what was computed, so that no caller prints null or renders NaN.
  const bool finite = allFinite(g.pixelFromWorld) && allFinite(g.clipFromWorld) && allFinite(g.detectorFromWorld) &&
                      allFinite(g.projection) && allFinite(g.pixelFromProjected) && allFinite(source) &&
                      allFinite(detector) && std::isfinite(g.magnificationAtIsocenter);
  if (!finite) {
    char text[160];
    std::snprintf(text, sizeof text, "SID %.6g mm, SOD %.6g mm, pixel pitch %.6g x %.6g mm", pose.sidMm, pose.sodMm,
                  pose.pixelPitchMm.x, pose.pixelPitchMm.y);
    return makeError(ErrorCode::NumericalFailure, std::string("the C-arm geometry of this pose is not finite (") + text +
                                                      "): its distances or offsets are too large to compute with");
  }
  return {};
}

Result<CarmGeometry> computeCarmGeometry(const CarmPose& pose, const CalibrationTable* calibration) {
  CarmGeometry g;
  AF_TRY(updateCarmGeometry(pose, calibration, g));
  return g;
}

ProjectedPoint project(const CarmGeometry& g, const Vec3& worldMm) {
  const Vec4 h = g.pixelFromWorld * Vec4(worldMm, 1.0);
  return {Vec2(h.x / h.w, h.y / h.w), h.w};
}

Vec3 pixelToDetectorPointWorld(const CarmGeometry& g, const Vec2& pixel) {
  const Vec2 mm = (pixel - g.detectorCenterPx()) * g.pixelPitchMm;
  return g.detectorCenterWorld + mm.x * g.detectorUWorld + mm.y * g.detectorVWorld;
}

Ray pixelRay(const CarmGeometry& g, const Vec2& pixel) {
  const Vec3 target = pixelToDetectorPointWorld(g, pixel);
  return {g.sourceWorld, glm::normalize(target - g.sourceWorld)};
}

}  // namespace af::geometry

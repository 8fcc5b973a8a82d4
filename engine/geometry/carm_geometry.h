// C-arm projection geometry: view, projection, viewport and Vulkan clip matrices for one pose,
// plus point projection and pixel back-projection. Double precision, recomputed every frame.
//
// Composition (pose conventions: carm_pose.h; deviations: calibration.h). With
//   R = Rz(primary) Rx(secondary)          the gantry rotation,
//   Q = exp([rotationDeg])                 the interpolated calibration rotation (I if ideal),
//   Dr = Ry(detectorRotation),  B0 = [u0 v0 n0] = [-x, -z, -y]  (n: detector normal, to source),
//   iso = isocenterMm - tableOffsetMm,
// the calibrated frame in world coordinates is
//   [u v n]  = R Q Dr B0
//   source   = iso + R (Q (0, -SOD, 0) + sourceOffsetMm)
//   detector = iso + R (Q ((0, SID - SOD, 0) - Dr (ox u0 + oy v0)) + detectorOffsetMm)
// with (ox, oy) = principalPointOffsetMm. The deviation rotation thus tilts the whole imaging
// chain about the isocenter, the detector rotation turns the panel about the (calibrated) central
// ray, and the offsets move source and detector independently, after which the source need no
// longer lie on the detector's axis: focal length f and principal point (px, py) are measured
// from the actual source, f = (S - D).n, px = (S - D).u, py = (S - D).v (ideal: SID, ox, oy).
//
// Matrices (4x4 on column vectors, world = patient RAS mm):
// - detectorFromWorld ("view"): rigid, origin at the detector centre, axes (u, v, n). It is the
//   rotation about the isocenter (R Q Dr B0)^T followed by the move from the isocenter to the
//   detector centre, i.e. T(-(R Q Dr B0)^T (D - iso)) (R Q Dr B0)^T T(-iso). Right-handed.
// - projection: the seed's eq. 2 generalised to an offset principal point and the calibrated f,
//       | f 0 -px 0 |
//       | 0 f -py 0 |     (x/w, y/w): detector-plane mm from the detector centre along (u, v);
//       | 0 0  1  0 |     w = f - z = depth from the source along the central ray, in mm;
//       | 0 0 -1  f |     z/w = z / (f - z) as in the seed; not a depth-buffer value (see clip).
// - pixelFromProjected (viewport): u = (W-1)/2 + x/pitch.u, v = (H-1)/2 + y/pitch.v; pixel (0,0)
//   is the centre of the top-left pixel, u along a row, v down the rows.
// - pixelFromWorld = pixelFromProjected * projection * detectorFromWorld (a 3x4 camera matrix in
//   rows 0, 1, 3; row 2 is unused).
// - clipFromWorld (Vulkan): x_ndc = 2 x / (W pitch.u) in [-1, 1] from the left edge of pixel
//   column 0 to the right edge of column W-1; y_ndc likewise down the rows (Vulkan's y points
//   down, so a W x H framebuffer with a plain viewport puts detector pixel (i, j) at framebuffer
//   pixel (i, j)); depth = far (d - near) / (d (far - near)) in [0, 1], d the distance from the
//   source along the central ray, near/far from the pose (clipNearMm, clipFarMm); clip w = d.
#pragma once

#include "core/math.h"
#include "core/result.h"
#include "geometry/calibration.h"
#include "geometry/carm_pose.h"

namespace af::geometry {

struct CarmGeometry {
  Mat4 detectorFromWorld{1.0};  // "view"
  Mat4 projection{1.0};
  Mat4 pixelFromProjected{1.0};
  Mat4 pixelFromWorld{1.0};
  Mat4 clipFromWorld{1.0};
  Vec3 sourceWorld{0.0};
  Vec3 detectorCenterWorld{0.0};
  Vec3 detectorUWorld{0.0};       // unit, along a row (increasing column)
  Vec3 detectorVWorld{0.0};       // unit, down the rows
  Vec3 detectorNormalWorld{0.0};  // unit, from the detector towards the source
  Vec3 isocenterWorld{0.0};       // after the table offset
  double focalLengthMm = 0.0;     // source to detector plane (SID when ideal)
  Vec2 principalPointMm{0.0};     // source foot point on the detector, from its centre, (u, v)
  Vec2 pixelPitchMm{1.0};
  int widthPx = 0;
  int heightPx = 0;
  double magnificationAtIsocenter = 1.0;  // f / (source to isocenter along the central ray)
  bool calibrated = false;

  Vec2 detectorCenterPx() const { return {0.5 * (widthPx - 1), 0.5 * (heightPx - 1)}; }
  // Size of one detector pixel back-projected to the isocenter plane.
  Vec2 isocenterMmPerPx() const { return pixelPitchMm / magnificationAtIsocenter; }
};

// The per-frame path: validates the pose, interpolates the calibration (nullptr: ideal geometry)
// and fills `out` without allocating. InvalidArgument for a bad pose, NumericalFailure when the
// calibrated geometry is degenerate (source not in front of the detector, isocenter outside).
Status updateCarmGeometry(const CarmPose& pose, const CalibrationTable* calibration, CarmGeometry& out);
Result<CarmGeometry> computeCarmGeometry(const CarmPose& pose, const CalibrationTable* calibration = nullptr);

struct ProjectedPoint {
  Vec2 pixel;      // (u, v) detector pixels, see pixelFromProjected
  double depthMm;  // from the source along the central ray; <= 0: behind the source, no image
  bool inFront() const { return depthMm > 0.0; }
};
ProjectedPoint project(const CarmGeometry& geometry, const Vec3& worldMm);

// The detector-plane point (world mm) at a (fractional) pixel position.
Vec3 pixelToDetectorPointWorld(const CarmGeometry& geometry, const Vec2& pixel);

struct Ray {
  Vec3 originMm;   // the source
  Vec3 direction;  // unit, from the source towards the pixel
  Vec3 at(double tMm) const { return originMm + tMm * direction; }
};
Ray pixelRay(const CarmGeometry& geometry, const Vec2& pixel);

}  // namespace af::geometry

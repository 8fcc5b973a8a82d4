// The C-arm pose: everything that defines one X-ray projection geometry except calibration.
//
// Convention (DESIGN.md, normative; world = patient RAS mm, +x right, +y anterior, +z superior):
// at primary = secondary = 0 the source is at iso - SOD * y, the detector centre at
// iso + (SID - SOD) * y, the detector column direction (u, along a row) is -x (patient left) and
// the row direction (v, down the rows) is -z (towards the feet). Seen on the displayed image
// (u right, v down) the viewer stands at the detector looking towards the source: the usual
// radiological display (patient left on the image right for an AP view).
//
// The pose rotates that frame about the isocenter by
//     R = Rz(primary) * Rx(secondary) * Ry(detectorRotation)          (right-handed, RAS)
// Rz turns the C about the patient's long axis (LAO > 0 puts the detector on the patient's left),
// Rx tilts it about the (already rotated) left-right axis (CRA > 0 moves the detector towards the
// head), Ry turns the detector about the central ray, which is +y in the unrotated frame. This is
// the seed's M = Rx Ry Rz (000, eq. 1): the same product of three elementary rotations about the
// isocenter, with the seed's axes named after its figure 1 (table axes) rather than RAS; here the
// outermost factor is the primary (z, cranio-caudal) axis and the innermost the central ray.
// Positive detector rotation therefore turns the detector axes counter-clockwise as seen on the
// displayed image, so the anatomy appears turned clockwise: a point at detector-plane coordinates
// (a, b) mm for rotation 0 lands at (cos D a - sin D b, sin D a + cos D b).
//
// principalPointOffsetMm: where the central ray (the perpendicular from the source, through the
// isocenter) hits the detector, relative to the detector centre, in detector (u, v) mm. The source
// and the isocenter stay on the central ray; the detector panel is shifted in its own plane by
// -offset, so the isocenter projects to pixel ((W-1)/2 + offset.u / pitch.u, (H-1)/2 + ...).
// In pixels: offsetPx = offsetMm / pixelPitchMm.
//
// tableOffsetMm: how far the table (and the patient on it) has moved, in world axes, since the
// world frame was registered to the C-arm. It is equivalent to moving the isocenter by
// -tableOffsetMm in world coordinates (the C-arm sees patient point X at X + tableOffset).
//
// Calibration deviations (calibration.h) compose inside R, between the pose rotation and the
// detector rotation; see carm_geometry.h for the complete formula.
#pragma once

#include <cmath>

#include "core/math.h"
#include "core/result.h"

namespace af::geometry {

struct CarmPose {
  double primaryDeg = 0.0;           // LAO > 0, RAO < 0; accepted range [-180, 180]
  double secondaryDeg = 0.0;         // CRA > 0, CAUD < 0; accepted range [-90, 90]
  double detectorRotationDeg = 0.0;  // about the central ray; accepted range [-180, 180]
  double sidMm = 1200.0;             // source to image (detector plane) distance
  double sodMm = 800.0;              // source to isocenter distance, 0 < SOD < SID
  int detectorWidthPx = 1024;        // columns (u)
  int detectorHeightPx = 1024;       // rows (v)
  Vec2 pixelPitchMm{0.3, 0.3};       // (u, v) pitch at the detector
  Vec2 principalPointOffsetMm{0.0, 0.0};
  Vec3 tableOffsetMm{0.0, 0.0, 0.0};
  Vec3 isocenterMm{0.0, 0.0, 0.0};  // world point the C-arm rotates about
  // Depth range of clipFromWorld (Vulkan depth 0 at near, 1 at far), as distances from the
  // source along the central ray. The defaults hold any real SID.
  double clipNearMm = 50.0;
  double clipFarMm = 2000.0;
};

inline constexpr double kMaxPrimaryDeg = 180.0;
inline constexpr double kMaxSecondaryDeg = 90.0;  // real C-arms reach about +-90 CRA/CAUD
inline constexpr double kMaxDetectorRotationDeg = 180.0;
inline constexpr int kMaxDetectorPx = 65536;

// How validation errors name each field: JSON keys by default; the command line passes its option
// names so that a message says "--sod" where the user typed --sod.
struct CarmPoseFieldNames {
  const char* primary = "primary_deg";
  const char* secondary = "secondary_deg";
  const char* detectorRotation = "detector_rotation_deg";
  const char* sid = "sid_mm";
  const char* sod = "sod_mm";
  const char* detectorPx = "detector_px";
  const char* pixelPitch = "pixel_mm";
  const char* principalPointOffset = "principal_point_offset_mm";
  const char* tableOffset = "table_offset_mm";
  const char* isocenter = "isocenter_mm";
  const char* clipRange = "clip_near_mm/clip_far_mm";
};

// The per-frame check, inline: one branch, true when every field is finite and in range. Every
// comparison is false for NaN, so any bad field makes it false; validateCarmPose then says which.
inline bool carmPoseWithinLimits(const CarmPose& p) {
  constexpr double kInf = INFINITY;
  const auto finite = [](double v) { return std::abs(v) < kInf; };
  return std::abs(p.primaryDeg) <= kMaxPrimaryDeg && std::abs(p.secondaryDeg) <= kMaxSecondaryDeg &&
         std::abs(p.detectorRotationDeg) <= kMaxDetectorRotationDeg && p.sodMm > 0.0 &&
         p.sodMm < p.sidMm && p.sidMm < kInf && p.detectorWidthPx >= 1 && p.detectorHeightPx >= 1 &&
         p.detectorWidthPx <= kMaxDetectorPx && p.detectorHeightPx <= kMaxDetectorPx &&
         p.pixelPitchMm.x > 0.0 && p.pixelPitchMm.x < kInf && p.pixelPitchMm.y > 0.0 &&
         p.pixelPitchMm.y < kInf && finite(p.principalPointOffsetMm.x) && finite(p.principalPointOffsetMm.y) &&
         finite(p.tableOffsetMm.x) && finite(p.tableOffsetMm.y) && finite(p.tableOffsetMm.z) &&
         finite(p.isocenterMm.x) && finite(p.isocenterMm.y) && finite(p.isocenterMm.z) &&
         p.clipNearMm > 0.0 && p.clipFarMm > p.clipNearMm && p.clipFarMm < kInf;
}

// Rejects non-physical or non-finite poses (SOD >= SID, SOD <= 0, pitch <= 0 or NaN, NaN/inf
// angles, angles out of range, empty detector, near >= far) with InvalidArgument. Cheap enough
// to run every frame (a few comparisons; strings are built only on failure).
Status validateCarmPose(const CarmPose& pose, const CarmPoseFieldNames& names = {});

}  // namespace af::geometry

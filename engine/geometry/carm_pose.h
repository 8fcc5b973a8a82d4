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
#include "core/input_range.h"

namespace af::geometry {

struct CarmPose {
  double primaryDeg = 0.0;           // LAO > 0, RAO < 0 (ranges: k*Range below)
  double secondaryDeg = 0.0;         // CRA > 0, CAUD < 0
  double detectorRotationDeg = 0.0;  // about the central ray
  double sidMm = 1200.0;             // source to image (detector plane) distance
  double sodMm = 800.0;              // source to isocenter distance, SOD < SID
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

// The valid range of every pose field (docs/INPUT_RANGES.md): the pose file, the `carm` options
// and every reader of a pose check these, through validateCarmPose.
inline constexpr InputRange kPrimaryDegRange{-180.0, 180.0, "deg", "a full turn of the C about the patient"};
inline constexpr InputRange kSecondaryDegRange{-90.0, 90.0, "deg", "real C-arms reach about +-90 CRA/CAUD"};
inline constexpr InputRange kDetectorRotationDegRange{-180.0, 180.0, "deg", "a full turn of the detector"};
inline constexpr InputRange kSidMmRange{100.0, 5000.0, "mm",
                                        "clinical C-arms have 900..1300 mm; the bounds keep every coordinate far inside "
                                        "the projection kernels' 32-bit floats"};
// SOD also lies below the SID (the isocenter is between source and detector).
inline constexpr InputRange kSodMmRange{10.0, 5000.0, "mm", "the isocenter lies between source and detector"};
inline constexpr InputRange kPixelPitchMmRange{0.01, 10.0, "mm",
                                               "flat panels have 0.1..0.2 mm, intensifiers about 0.3..0.5 mm"};
inline constexpr InputRange kDetectorPxRange{1.0, 8192.0, "px",
                                             "the largest panels have about 3000 px a side; 8192^2 float pixels are "
                                             "256 MiB, so larger sizes are refused before any image is allocated",
                                             true};
inline constexpr InputRange kPrincipalPointOffsetMmRange{-1000.0, 1000.0, "mm", "beyond any detector's extent"};
inline constexpr InputRange kPositionMmRange{-1e6, 1e6, "mm",
                                            "world coordinates may lie far from the origin (tested at 1e5 mm); "
                                            "the projection kernels take 1e7 mm"};
inline constexpr InputRange kClipMmRange{1e-3, 1e5, "mm", "distances from the source; near < far"};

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
  const char* clipNear = "clip_near_mm";
  const char* clipFar = "clip_far_mm";
};

// The per-frame check, inline: one branch, true when every field is finite and in range. Every
// comparison is false for NaN, so any bad field makes it false; validateCarmPose then says which.
inline bool carmPoseWithinLimits(const CarmPose& p) {
  const auto in = [](double v, const InputRange& r) { return v >= r.min && v <= r.max; };
  const auto in2 = [&](const Vec2& v, const InputRange& r) { return in(v.x, r) && in(v.y, r); };
  const auto in3 = [&](const Vec3& v, const InputRange& r) { return in(v.x, r) && in(v.y, r) && in(v.z, r); };
  return in(p.primaryDeg, kPrimaryDegRange) && in(p.secondaryDeg, kSecondaryDegRange) &&
         in(p.detectorRotationDeg, kDetectorRotationDegRange) && in(p.sidMm, kSidMmRange) &&
         in(p.sodMm, kSodMmRange) && p.sodMm < p.sidMm && in(p.detectorWidthPx, kDetectorPxRange) &&
         in(p.detectorHeightPx, kDetectorPxRange) && in2(p.pixelPitchMm, kPixelPitchMmRange) &&
         in2(p.principalPointOffsetMm, kPrincipalPointOffsetMmRange) && in3(p.tableOffsetMm, kPositionMmRange) &&
         in3(p.isocenterMm, kPositionMmRange) && in(p.clipNearMm, kClipMmRange) && in(p.clipFarMm, kClipMmRange) &&
         p.clipFarMm > p.clipNearMm;
}

// Rejects a pose with any field outside its range above (NaN and inf included), SOD >= SID or
// near >= far, with InvalidArgument naming the field, the value and the range. Cheap enough
// to run every frame (a few comparisons; strings are built only on failure).
Status validateCarmPose(const CarmPose& pose, const CarmPoseFieldNames& names = {});

}  // namespace af::geometry

#include "geometry/carm_pose.h"

#include <string>

namespace af::geometry {
namespace {

Error invalid(const char* field, const std::string& problem) {
  return makeError(ErrorCode::InvalidArgument, std::string(field) + ": " + problem);
}

}  // namespace

Status validateCarmPose(const CarmPose& p, const CarmPoseFieldNames& n) {
  if (carmPoseWithinLimits(p)) return {};
  AF_TRY(checkRange(p.primaryDeg, kPrimaryDegRange, n.primary));
  AF_TRY(checkRange(p.secondaryDeg, kSecondaryDegRange, n.secondary));
  AF_TRY(checkRange(p.detectorRotationDeg, kDetectorRotationDegRange, n.detectorRotation));
  AF_TRY(checkRange(p.sidMm, kSidMmRange, n.sid));
  AF_TRY(checkRange(p.sodMm, kSodMmRange, n.sod));
  if (!(p.sodMm < p.sidMm))
    return invalid(n.sod, formatValue(p.sodMm) + " mm must be smaller than the SID, " + formatValue(p.sidMm) +
                              " mm (the isocenter lies between source and detector)");
  const double detector[2] = {double(p.detectorWidthPx), double(p.detectorHeightPx)};
  AF_TRY(checkEachInRange(detector, 2, kDetectorPxRange, n.detectorPx));
  const double pitch[2] = {p.pixelPitchMm.x, p.pixelPitchMm.y};
  AF_TRY(checkEachInRange(pitch, 2, kPixelPitchMmRange, n.pixelPitch));
  const double principal[2] = {p.principalPointOffsetMm.x, p.principalPointOffsetMm.y};
  AF_TRY(checkEachInRange(principal, 2, kPrincipalPointOffsetMmRange, n.principalPointOffset));
  const double table[3] = {p.tableOffsetMm.x, p.tableOffsetMm.y, p.tableOffsetMm.z};
  AF_TRY(checkEachInRange(table, 3, kPositionMmRange, n.tableOffset));
  const double iso[3] = {p.isocenterMm.x, p.isocenterMm.y, p.isocenterMm.z};
  AF_TRY(checkEachInRange(iso, 3, kPositionMmRange, n.isocenter));
  AF_TRY(checkRange(p.clipNearMm, kClipMmRange, n.clipNear));
  AF_TRY(checkRange(p.clipFarMm, kClipMmRange, n.clipFar));
  if (!(p.clipFarMm > p.clipNearMm))
    return invalid(n.clipFar, formatValue(p.clipFarMm) + " mm must be larger than " + n.clipNear + ", " +
                                  formatValue(p.clipNearMm) + " mm");
  return {};
}

}  // namespace af::geometry

#include "geometry/carm_pose.h"

#include <cmath>
#include <sstream>

namespace af::geometry {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

Error invalid(const char* field, const std::string& problem) {
  return makeError(ErrorCode::InvalidArgument, std::string(field) + ": " + problem);
}

bool finite2(const Vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

Status checkAngle(double deg, double maxAbsDeg, const char* field, const char* what) {
  if (!std::isfinite(deg)) return invalid(field, std::string(what) + " must be finite, got " + fmt(deg));
  if (std::abs(deg) > maxAbsDeg)
    return invalid(field, std::string(what) + " " + fmt(deg) + " deg is outside [-" +
                              fmt(maxAbsDeg) + ", " + fmt(maxAbsDeg) + "]");
  return {};
}

}  // namespace

Status validateCarmPose(const CarmPose& p, const CarmPoseFieldNames& n) {
  if (carmPoseWithinLimits(p)) return {};
  AF_TRY(checkAngle(p.primaryDeg, kMaxPrimaryDeg, n.primary, "primary angle (LAO > 0)"));
  AF_TRY(checkAngle(p.secondaryDeg, kMaxSecondaryDeg, n.secondary, "secondary angle (CRA > 0)"));
  AF_TRY(checkAngle(p.detectorRotationDeg, kMaxDetectorRotationDeg, n.detectorRotation,
                    "detector rotation"));
  if (!std::isfinite(p.sidMm) || p.sidMm <= 0.0)
    return invalid(n.sid, "SID must be a finite positive distance in mm, got " + fmt(p.sidMm));
  if (!std::isfinite(p.sodMm) || p.sodMm <= 0.0)
    return invalid(n.sod, "SOD must be a finite positive distance in mm, got " + fmt(p.sodMm));
  if (p.sodMm >= p.sidMm)
    return invalid(n.sod, "SOD " + fmt(p.sodMm) + " mm must be smaller than SID " +
                              fmt(p.sidMm) + " mm (the isocenter lies between source and detector)");
  if (p.detectorWidthPx < 1 || p.detectorHeightPx < 1 || p.detectorWidthPx > kMaxDetectorPx ||
      p.detectorHeightPx > kMaxDetectorPx)
    return invalid(n.detectorPx, "detector size must be 1.." + std::to_string(kMaxDetectorPx) +
                                     " pixels per side, got " + std::to_string(p.detectorWidthPx) +
                                     " x " + std::to_string(p.detectorHeightPx));
  if (!finite2(p.pixelPitchMm) || p.pixelPitchMm.x <= 0.0 || p.pixelPitchMm.y <= 0.0)
    return invalid(n.pixelPitch, "pixel pitch must be finite and positive in mm, got (" +
                                     fmt(p.pixelPitchMm.x) + ", " + fmt(p.pixelPitchMm.y) + ")");
  if (!finite2(p.principalPointOffsetMm))
    return invalid(n.principalPointOffset, "principal point offset must be finite");
  if (!allFinite(p.tableOffsetMm)) return invalid(n.tableOffset, "table offset must be finite");
  if (!allFinite(p.isocenterMm)) return invalid(n.isocenter, "isocenter must be finite");
  if (!std::isfinite(p.clipNearMm) || !std::isfinite(p.clipFarMm) || p.clipNearMm <= 0.0 ||
      p.clipFarMm <= p.clipNearMm)
    return invalid(n.clipRange, "clip range needs 0 < near < far (finite mm from the source), got " +
                                    fmt(p.clipNearMm) + " .. " + fmt(p.clipFarMm));
  return {};
}

}  // namespace af::geometry

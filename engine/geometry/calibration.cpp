#include "geometry/calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "geometry/carm_pose.h"

namespace af::geometry {
namespace {

constexpr double kAngleTolDeg = detail::kCalibrationAngleTolDeg;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

Error invalid(const std::string& message) {
  return makeError(ErrorCode::InvalidArgument, "calibration table: " + message);
}

// The angles must lie inside the pose's range (kPrimaryDegRange, kSecondaryDegRange), to the grid
// tolerance.
Status checkGrid(const AngleGrid& g, const char* axis, double limitDeg, double maxSpanDeg) {
  if (g.count < 2)
    return invalid(std::string(axis) + " grid needs at least 2 angles, got " + std::to_string(g.count));
  if (!std::isfinite(g.startDeg) || !std::isfinite(g.stepDeg) || g.stepDeg <= 0.0)
    return invalid(std::string(axis) + " grid needs a finite start and a positive step, got start " +
                   formatValue(g.startDeg) + " deg and step " + formatValue(g.stepDeg) + " deg");
  if (g.startDeg < -limitDeg - kAngleTolDeg || g.endDeg() > limitDeg + kAngleTolDeg)
    return invalid(std::string(axis) + " angles " + fmt(g.startDeg) + " .. " + fmt(g.endDeg()) +
                   " leave [-" + fmt(limitDeg) + ", " + fmt(limitDeg) + "]");
  if (g.endDeg() - g.startDeg > maxSpanDeg + kAngleTolDeg)
    return invalid(std::string(axis) + " grid spans more than " + fmt(maxSpanDeg) + " deg");
  return {};
}

std::string where(const AngleGrid& p, const AngleGrid& s, int i, int j) {
  return "sample at primary " + fmt(p.angleDeg(i)) + " secondary " + fmt(s.angleDeg(j)) + " deg";
}

Status checkComponents(const Vec3& v, const InputRange& r, const std::string& field) {
  const double components[3] = {v.x, v.y, v.z};
  const Status s = checkEachInRange(components, 3, r, field);
  return s.ok() ? s : Status(s.error().withContext("calibration table"));
}

bool sameDeviation(const CalibrationDeviation& a, const CalibrationDeviation& b) {
  return a.rotationDeg == b.rotationDeg && a.sourceOffsetMm == b.sourceOffsetMm &&
         a.detectorOffsetMm == b.detectorOffsetMm;
}

}  // namespace

Status validateCalibrationDeviation(const CalibrationDeviation& d, const std::string& at) {
  AF_TRY(checkComponents(d.rotationDeg, kCalibrationRotationDegRange, at + ": rotation_deg"));
  AF_TRY(checkComponents(d.sourceOffsetMm, kCalibrationOffsetMmRange, at + ": source_offset_mm"));
  AF_TRY(checkComponents(d.detectorOffsetMm, kCalibrationOffsetMmRange, at + ": detector_offset_mm"));
  if (glm::length(d.rotationDeg) > kMaxCalibrationRotationDeg)
    return invalid(at + ": rotation_deg: the angle |" + formatValue(d.rotationDeg.x) + ", " +
                   formatValue(d.rotationDeg.y) + ", " + formatValue(d.rotationDeg.z) + "| = " +
                   fmt(glm::length(d.rotationDeg)) + " deg exceeds " + fmt(kMaxCalibrationRotationDeg) + " deg");
  return {};
}

Result<CalibrationTable> CalibrationTable::create(const AngleGrid& primary, const AngleGrid& secondary,
                                                  std::vector<CalibrationDeviation> samples,
                                                  std::string description) {
  AF_TRY(checkGrid(primary, "primary", kPrimaryDegRange.max, 360.0));
  AF_TRY(checkGrid(secondary, "secondary", kSecondaryDegRange.max, 180.0));
  const size_t expected = static_cast<size_t>(primary.count) * secondary.count;
  if (samples.size() != expected)
    return invalid("expected " + std::to_string(expected) + " samples (" +
                   std::to_string(primary.count) + " primary x " + std::to_string(secondary.count) +
                   " secondary angles), got " + std::to_string(samples.size()));
  for (int j = 0; j < secondary.count; ++j)
    for (int i = 0; i < primary.count; ++i)
      AF_TRY(validateCalibrationDeviation(samples[static_cast<size_t>(j) * primary.count + i],
                            where(primary, secondary, i, j)));

  CalibrationTable table;
  table.primary_ = primary;
  table.secondary_ = secondary;
  table.primaryInvStep_ = 1.0 / primary.stepDeg;
  table.secondaryInvStep_ = 1.0 / secondary.stepDeg;
  table.primaryWraps_ = std::abs(primary.count * primary.stepDeg - 360.0) < kAngleTolDeg;
  const bool spansFullCircle = std::abs(primary.endDeg() - primary.startDeg - 360.0) < kAngleTolDeg;
  if (spansFullCircle) {
    for (int j = 0; j < secondary.count; ++j) {
      const auto& first = samples[static_cast<size_t>(j) * primary.count];
      const auto& last = samples[static_cast<size_t>(j) * primary.count + primary.count - 1];
      if (!sameDeviation(first, last))
        return invalid(where(primary, secondary, 0, j) + " and " +
                       where(primary, secondary, primary.count - 1, j) +
                       " describe the same pose but differ");
    }
  }
  table.samples_ = std::move(samples);
  table.description_ = std::move(description);
  return table;
}

bool CalibrationTable::covers(double primaryDeg, double secondaryDeg) const {
  const auto inside = [](double a, const AngleGrid& g) {
    return a >= g.startDeg - kAngleTolDeg && a <= g.endDeg() + kAngleTolDeg;
  };
  return (primaryWraps_ || inside(primaryDeg, primary_)) && inside(secondaryDeg, secondary_);
}

}  // namespace af::geometry

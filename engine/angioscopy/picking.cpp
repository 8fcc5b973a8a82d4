#include "angioscopy/picking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace af::angioscopy {

Status validatePickSettings(const PickSettings& s) {
  auto bad = [](const std::string& m) { return makeError(ErrorCode::InvalidArgument, m); };
  if (!(s.opacityThreshold > 0.0 && s.opacityThreshold < 1.0))
    return bad("opacity threshold " + std::to_string(s.opacityThreshold) + " is outside (0, 1)");
  if (!(s.sampleOpacityThreshold >= 0.0 && s.sampleOpacityThreshold < 1.0))
    return bad("sample opacity threshold " + std::to_string(s.sampleOpacityThreshold) + " is outside [0, 1)");
  if (s.stepMm != 0.0) AF_TRY(checkRange(s.stepMm, kPickStepMmRange, "pick step"));  // 0: the default
  if (!(s.maxDistanceMm > 0.0 && s.maxDistanceMm <= 1e6))
    return bad("pick distance " + std::to_string(s.maxDistanceMm) + " mm is outside (0, 1e6] mm");
  return {};
}

namespace {

// [t0, t1] of o + t d inside the voxel box [-1/2, n - 1/2] (voxel coordinates), or empty.
bool clipToGrid(const Vec3& vo, const Vec3& vd, const Dims3& dims, double& t0, double& t1) {
  for (int a = 0; a < 3; ++a) {
    const double lo = -0.5, hi = double(dims[a]) - 0.5;
    if (vd[a] == 0.0) {
      if (vo[a] < lo || vo[a] > hi) return false;
    } else {
      const double ta = (lo - vo[a]) / vd[a], tb = (hi - vo[a]) / vd[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
  }
  return t0 <= t1;
}

}  // namespace

Result<PickResult> pickAlongRay(const OpacityField& field, const Vec3& originMm, const Vec3& direction, double nearMm,
                                const PickSettings& s) {
  AF_TRY(validatePickSettings(s));
  if (!allFinite(originMm) || !allFinite(direction) || !(glm::length(direction) > 1e-12) || !std::isfinite(nearMm))
    return makeError(ErrorCode::InvalidArgument, "pick ray needs a finite origin and a finite, non-zero direction");
  const Vec3 d = glm::normalize(direction);
  const double h = s.stepMm > 0.0 ? s.stepMm : field.minSpacingMm() / 8.0;
  PickResult r;
  double t0 = std::max(nearMm, 0.0), t1 = std::min(s.maxDistanceMm, std::numeric_limits<double>::max());
  const Vec3 vo = field.voxelOf(originMm), vd = Mat3(field.voxelFromWorld()) * d;
  if (!clipToGrid(vo, vd, field.dims(), t0, t1)) return r;
  const double T = s.opacityThreshold;
  double A = 0.0;
  const int64_t n = int64_t(std::ceil((t1 - t0) / h));
  for (int64_t k = 0; k < n; ++k) {
    const double segStart = t0 + double(k) * h, segLength = std::min(h, t1 - segStart);
    const double tau = field.extinctionAt(originMm + (segStart + 0.5 * segLength) * d);
    ++r.samples;
    const double alpha = -std::expm1(-tau * segLength);
    if (alpha < s.sampleOpacityThreshold || tau <= 0.0) continue;
    const double next = A + (1.0 - A) * alpha;
    if (next >= T) {
      const double into = std::clamp(std::log((1.0 - A) / (1.0 - T)) / tau, 0.0, segLength);
      r.hit = true;
      r.distanceMm = segStart + into;
      r.pointMm = originMm + r.distanceMm * d;
      r.accumulatedOpacity = T;
      r.value = field.valueAt(r.pointMm);
      const Vec3 g = field.gradientAt(r.pointMm);
      if (glm::length(g) > 1e-12) {
        r.normal = glm::normalize(g);
        if (glm::dot(r.normal, d) > 0.0) r.normal = -r.normal;
      }
      return r;
    }
    A = next;
  }
  r.accumulatedOpacity = A;
  return r;
}

}  // namespace af::angioscopy

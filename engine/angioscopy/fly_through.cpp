#include "angioscopy/fly_through.h"

#include <algorithm>
#include <cmath>

namespace af::angioscopy {

Result<FlyThrough> FlyThrough::create(const std::vector<Vec3>& pts, const Vec3& initialUp, double lookAheadMm) {
  AF_TRY(checkRange(lookAheadMm, kLookAheadMmRange, "fly-through look-ahead"));
  if (!allFinite(initialUp)) return makeError(ErrorCode::InvalidArgument, "fly-through up vector must be finite");
  FlyThrough f;
  f.lookAheadMm_ = lookAheadMm;
  for (const Vec3& p : pts) {
    if (!allFinite(p)) return makeError(ErrorCode::InvalidArgument, "fly-through points must be finite");
    if (!f.points_.empty() && glm::length(p - f.points_.back()) < 1e-9) continue;  // repeated point
    f.points_.push_back(p);
  }
  if (f.points_.size() < 2) return makeError(ErrorCode::InvalidArgument, "a fly-through needs at least two distinct points");
  f.arc_.assign(1, 0.0);
  for (size_t i = 1; i < f.points_.size(); ++i) f.arc_.push_back(f.arc_.back() + glm::length(f.points_[i] - f.points_[i - 1]));
  // Double reflection (rotation-minimising frame) along the segment tangents.
  const size_t n = f.points_.size();
  auto tangent = [&](size_t i) {  // of the segment leaving point i (the last: the one arriving)
    const size_t a = std::min(i, n - 2);
    return glm::normalize(f.points_[a + 1] - f.points_[a]);
  };
  Vec3 t0 = tangent(0);
  Vec3 r = initialUp - glm::dot(initialUp, t0) * t0;
  if (glm::length(r) < 1e-9) {  // up along the vessel: any perpendicular
    r = std::abs(t0.z) < 0.9 ? glm::cross(t0, Vec3(0, 0, 1)) : glm::cross(t0, Vec3(1, 0, 0));
  }
  r = glm::normalize(r);
  f.upAt_.push_back(r);
  for (size_t i = 0; i + 1 < n; ++i) {
    const Vec3 ti = tangent(i), tn = tangent(i + 1);
    const Vec3 v1 = f.points_[i + 1] - f.points_[i];
    const double c1 = glm::dot(v1, v1);
    const Vec3 rL = r - (2.0 / c1) * glm::dot(v1, r) * v1, tL = ti - (2.0 / c1) * glm::dot(v1, ti) * v1;
    const Vec3 v2 = tn - tL;
    const double c2 = glm::dot(v2, v2);
    r = c2 > 1e-20 ? rL - (2.0 / c2) * glm::dot(v2, rL) * v2 : rL;
    r = glm::normalize(r - glm::dot(r, tn) * tn);
    f.upAt_.push_back(r);
  }
  return f;
}

Vec3 FlyThrough::pointAt(double s) const {
  s = std::clamp(s, 0.0, arc_.back());
  const size_t i = size_t(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin());
  if (i >= arc_.size()) return points_.back();
  const size_t a = i - 1;
  const double w = (s - arc_[a]) / (arc_[a + 1] - arc_[a]);
  return points_[a] + w * (points_[a + 1] - points_[a]);
}

CameraPose FlyThrough::poseAt(double s) const {
  s = std::clamp(s, 0.0, arc_.back());
  CameraPose p;
  p.positionMm = pointAt(s);
  const double L = std::max(lookAheadMm_, 1e-6);
  Vec3 chord = pointAt(s + L) - pointAt(s - L);
  if (glm::length(chord) < 1e-12) chord = points_.back() - points_.front();
  p.forward = glm::normalize(chord);
  // The transported up at the segment containing s, interpolated to the next vertex's.
  const size_t i = std::min(size_t(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()), arc_.size() - 1);
  const size_t a = i == 0 ? 0 : i - 1;
  const double w = arc_[a + 1] > arc_[a] ? std::clamp((s - arc_[a]) / (arc_[a + 1] - arc_[a]), 0.0, 1.0) : 0.0;
  Vec3 up = (1.0 - w) * upAt_[a] + w * upAt_[std::min(a + 1, upAt_.size() - 1)];
  up -= glm::dot(up, p.forward) * p.forward;
  if (glm::length(up) < 1e-9) up = std::abs(p.forward.z) < 0.9 ? glm::cross(p.forward, Vec3(0, 0, 1)) : glm::cross(p.forward, Vec3(1, 0, 0));
  p.up = glm::normalize(up);
  return p;
}

CameraPose FlyThrough::advance(double speed, double dt) {
  if (std::isfinite(speed) && std::isfinite(dt) && dt > 0.0) s_ = std::clamp(s_ + speed * dt, 0.0, arc_.back());
  return poseAt(s_);
}

void FlyThrough::seek(double s) {
  if (std::isfinite(s)) s_ = std::clamp(s, 0.0, arc_.back());
}

}  // namespace af::angioscopy

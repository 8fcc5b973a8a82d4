#include "angioscopy/camera_physics.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace af::angioscopy {

Status validateCameraBody(const CameraBody& b) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(b.mass, 1e-6, 1e6) || !in(b.inertia, 1e-6, 1e6))
    return makeError(ErrorCode::InvalidArgument, "camera mass and inertia must be in [1e-6, 1e6]");
  if (!in(b.baseFriction, 0.0, 1e4) || !in(b.wallFriction, 0.0, 1e6) || !in(b.angularFriction, 0.0, 1e4))
    return makeError(ErrorCode::InvalidArgument, "camera friction coefficients must be finite and non-negative");
  if (!in(b.probeRadiusMm, 0.0, 100.0)) return makeError(ErrorCode::InvalidArgument, "camera probe radius must be in [0, 100] mm");
  if (!(b.opacityLimit > 0.0 && b.opacityLimit <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "camera opacity limit must be in (0, 1]");
  return {};
}

namespace {

Status orthonormalize(Vec3& forward, Vec3& up) {
  if (!allFinite(forward) || !allFinite(up) || glm::length(forward) < 1e-12)
    return makeError(ErrorCode::InvalidArgument, "camera direction must be finite and non-zero");
  forward = glm::normalize(forward);
  Vec3 u = up - glm::dot(up, forward) * forward;
  if (glm::length(u) < 1e-9) return makeError(ErrorCode::InvalidArgument, "camera up must not be parallel to its direction");
  up = glm::normalize(u);
  return {};
}

// Rotation of v about the unit axis by angle (Rodrigues).
Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
}

}  // namespace

Result<CameraPhysics> CameraPhysics::create(const OpacityField& field, const CameraBody& body, const CameraState& start) {
  AF_TRY(validateCameraBody(body));
  CameraPhysics p(field, body);
  CameraState s = start;
  AF_TRY(orthonormalize(s.forward, s.up));
  if (!allFinite(s.positionMm) || !allFinite(s.velocityMmPerS) || !allFinite(s.angularVelocityLocal))
    return makeError(ErrorCode::InvalidArgument, "camera state must be finite");
  if (!p.isFree(s.positionMm))
    return makeError(ErrorCode::InvalidArgument, "the camera cannot start there: the point is outside the volume or in an opaque region");
  p.state_ = s;
  return p;
}

bool CameraPhysics::isFree(const Vec3& x) const {
  return field_->contains(x) && field_->cellOpacity(x) < body_.opacityLimit;
}

double CameraPhysics::opacityAround(const Vec3& x) const {
  const Vec3 f = state_.forward, u = state_.up, r = glm::cross(f, u);
  double o = field_->opacityAt(x);
  if (body_.probeRadiusMm > 0.0)
    for (const Vec3& a : {f, -f, u, -u, r, -r}) {
      const Vec3 q = x + body_.probeRadiusMm * a;
      o = std::max(o, field_->contains(q) ? field_->opacityAt(q) : 1.0);  // outside the volume: a wall
    }
  return o;
}

double CameraPhysics::localOpacity() const { return opacityAround(state_.positionMm); }

Vec3 CameraPhysics::walk(const Vec3& from, const Vec3& move, bool& blocked) const {
  blocked = false;
  const double length = glm::length(move);
  if (!(length > 0.0)) return from;
  const double sub = 0.25 * field_->minSpacingMm();
  const int n = int(std::ceil(length / sub));
  Vec3 at = from;
  for (int i = 1; i <= n; ++i) {
    const Vec3 next = from + move * (double(i) / n);
    if (!isFree(next)) {
      blocked = true;
      return at;
    }
    at = next;
  }
  return at;
}

StepReport CameraPhysics::step(const CameraInput& in, double dt) {
  StepReport rep;
  if (!(dt > 0.0 && dt <= 1.0) || !allFinite(in.forceLocal) || !allFinite(in.torqueLocal)) return rep;
  CameraState& s = state_;
  const Vec3 r = glm::cross(s.forward, s.up);
  const double o = opacityAround(s.positionMm);
  rep.friction = body_.baseFriction + body_.wallFriction * o;
  // Rotation first (it changes the frame the force is given in only for the next step).
  s.angularVelocityLocal =
      (s.angularVelocityLocal + in.torqueLocal / body_.inertia * dt) / (1.0 + body_.angularFriction * dt);
  const Vec3 w = s.angularVelocityLocal.x * r + s.angularVelocityLocal.y * s.up + s.angularVelocityLocal.z * s.forward;
  const double angle = glm::length(w) * dt;
  if (angle > 0.0) {
    const Vec3 axis = glm::normalize(w);
    Vec3 f = rotate(s.forward, axis, angle), u = rotate(s.up, axis, angle);
    if (orthonormalize(f, u).ok()) {
      s.forward = f;
      s.up = u;
    }
  }
  const Vec3 force = in.forceLocal.x * r + in.forceLocal.y * s.up + in.forceLocal.z * s.forward;
  s.velocityMmPerS = (s.velocityMmPerS + force / body_.mass * dt) / (1.0 + rep.friction * dt);
  const Vec3 move = s.velocityMmPerS * dt;
  bool blocked = false;
  const Vec3 start = s.positionMm;
  Vec3 reached = walk(start, move, blocked);
  if (blocked) {
    rep.contact = true;
    // The wall's normal from the opacity's rise: the value gradient points into the brighter
    // lumen when the wall is darker, so use the direction of decreasing opacity, estimated by
    // central differences of the field's opacity at the stop point.
    const double e = 0.5 * field_->minSpacingMm();
    Vec3 g{0.0};
    for (int a = 0; a < 3; ++a) {
      Vec3 d{0.0};
      d[a] = e;
      g[a] = field_->opacityAt(reached + d) - field_->opacityAt(reached - d);
    }
    Vec3 n = glm::length(g) > 1e-12 ? -glm::normalize(g) : -glm::normalize(move);
    // Remove the velocity into the wall and slide the rest of the move along it.
    const double into = glm::dot(s.velocityMmPerS, n);
    if (into < 0.0) s.velocityMmPerS -= into * n;
    const Vec3 rest = (start + move) - reached;
    const Vec3 slide = rest - glm::dot(rest, n) * n;
    bool blockedAgain = false;
    reached = walk(reached, slide, blockedAgain);
    if (blockedAgain) s.velocityMmPerS = Vec3(0.0);
  }
  rep.movedMm = glm::length(reached - start);
  s.positionMm = reached;
  return rep;
}

geometry::PinholeParams CameraPhysics::view(double fovDeg, int width, int height, double nearMm) const {
  geometry::PinholeParams p;
  p.eyeMm = state_.positionMm;
  p.direction = state_.forward;
  p.up = state_.up;
  p.fovDeg = fovDeg;
  p.width = width;
  p.height = height;
  p.nearMm = nearMm;
  return p;
}

Status CameraPhysics::teleport(const Vec3& positionMm, const Vec3& forward, const Vec3& up) {
  Vec3 f = forward, u = up;
  AF_TRY(orthonormalize(f, u));
  if (!allFinite(positionMm) || !isFree(positionMm))
    return makeError(ErrorCode::InvalidArgument, "the camera cannot be placed there: outside the volume or in an opaque region");
  state_.positionMm = positionMm;
  state_.forward = f;
  state_.up = u;
  state_.velocityMmPerS = Vec3(0.0);
  state_.angularVelocityLocal = Vec3(0.0);
  return {};
}

}  // namespace af::angioscopy

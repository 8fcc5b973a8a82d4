#include "fluoro/guidewire_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace af::fluoro {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Narrows [t0, t1] to the half-space (x - p).n <= 0 along the ray.
void clipToHalfSpace(const Vec3& source, const Vec3& direction, const Vec3& p, const Vec3& n, double& t0, double& t1) {
  const double denom = glm::dot(direction, n);
  const double value = glm::dot(source - p, n);  // at t = 0
  if (std::abs(denom) < 1e-15) {
    if (value > 0.0) t1 = -kInf;
    return;
  }
  const double t = -value / denom;
  if (denom > 0.0) t1 = std::min(t1, t);
  else t0 = std::max(t0, t);
}

struct Piece {
  Vec3 a, b, startNormal, endNormal;
  double muPerMm;
};

}  // namespace

Status validateGuidewireSpec(const GuidewireSpec& s) {
  if (!(s.diameterMm > 0.0 && s.diameterMm <= 10.0))
    return makeError(ErrorCode::InvalidArgument, "guidewire diameter must be in (0, 10] mm");
  if (!(s.muPerMm >= 0.0 && s.muPerMm < 1e3) || !(s.tipMuPerMm >= 0.0 && s.tipMuPerMm < 1e3))
    return makeError(ErrorCode::InvalidArgument, "guidewire attenuation must be in [0, 1000) per mm");
  if (!(s.tipLengthMm >= 0.0 && s.tipLengthMm < 1e4))
    return makeError(ErrorCode::InvalidArgument, "guidewire tip length must be in [0, 10000) mm");
  return {};
}

double chordThroughPiece(const Vec3& source, const Vec3& direction, const Vec3& a, const Vec3& b, double radiusMm,
                         const Vec3& startNormal, const Vec3& endNormal) {
  const Vec3 axisVector = b - a;
  const double axisLength = glm::length(axisVector);
  if (!(axisLength > 0.0)) return 0.0;
  const Vec3 axis = axisVector / axisLength;
  // Infinite cylinder: |m_perp + t w_perp|^2 = r^2, perpendicular parts relative to the axis.
  const Vec3 m = source - a;
  const Vec3 wPerp = direction - glm::dot(direction, axis) * axis;
  const Vec3 mPerp = m - glm::dot(m, axis) * axis;
  const double qa = glm::dot(wPerp, wPerp), qb = glm::dot(mPerp, wPerp), qc = glm::dot(mPerp, mPerp) - radiusMm * radiusMm;
  double t0 = 0.0, t1 = kInf;
  if (qa < 1e-18) {
    if (qc > 0.0) return 0.0;  // parallel to the axis, outside the tube
  } else {
    const double disc = qb * qb - qa * qc;
    if (disc <= 0.0) return 0.0;
    const double root = std::sqrt(disc);
    t0 = std::max(t0, (-qb - root) / qa);
    t1 = std::min(t1, (-qb + root) / qa);
  }
  clipToHalfSpace(source, direction, a, -startNormal, t0, t1);  // (x - a).n_start >= 0
  clipToHalfSpace(source, direction, b, endNormal, t0, t1);     // (x - b).n_end <= 0
  return t1 > t0 ? t1 - t0 : 0.0;
}

Status addGuidewireDepth(const geometry::CarmGeometry& g, const std::vector<Vec3>& polyline, const GuidewireSpec& spec,
                         Image& depth, int samplesPerAxis) {
  AF_TRY(validateGuidewireSpec(spec));
  if (depth.width != g.widthPx || depth.height != g.heightPx || depth.channels != 1)
    return makeError(ErrorCode::InvalidArgument, "guidewire depth image must match the detector (1 channel)");
  if (samplesPerAxis < 1 || samplesPerAxis > 16)
    return makeError(ErrorCode::InvalidArgument, "guidewire samples per pixel axis must be 1..16");
  if (polyline.size() < 2) return {};

  // Split at the start of the tip coil so every piece has one attenuation.
  std::vector<double> arc(polyline.size(), 0.0);
  for (size_t i = 1; i < polyline.size(); ++i) arc[i] = arc[i - 1] + glm::length(polyline[i] - polyline[i - 1]);
  const double tipStart = arc.back() - spec.tipLengthMm;
  std::vector<Vec3> pts;
  std::vector<double> ptsArc;
  for (size_t i = 0; i < polyline.size(); ++i) {
    if (i > 0 && arc[i - 1] < tipStart && arc[i] > tipStart) {
      const double f = (tipStart - arc[i - 1]) / (arc[i] - arc[i - 1]);
      pts.push_back(polyline[i - 1] + f * (polyline[i] - polyline[i - 1]));
      ptsArc.push_back(tipStart);
    }
    if (i > 0 && glm::length(polyline[i] - pts.back()) < 1e-9) continue;
    pts.push_back(polyline[i]);
    ptsArc.push_back(arc[i]);
  }
  if (pts.size() < 2) return {};
  std::vector<Vec3> dirs(pts.size() - 1);
  for (size_t i = 0; i + 1 < pts.size(); ++i) dirs[i] = glm::normalize(pts[i + 1] - pts[i]);
  // The mitre plane at a joint has the mean of the two directions as its normal; a joint that
  // folds back on itself (mean ~ 0) falls back to the incoming direction.
  auto jointNormal = [&](size_t joint) {
    if (joint == 0) return dirs.front();
    if (joint == dirs.size()) return dirs.back();
    const Vec3 sum = dirs[joint - 1] + dirs[joint];
    const double len = glm::length(sum);
    return len > 1e-6 ? sum / len : dirs[joint - 1];
  };

  const double radius = 0.5 * spec.diameterMm;
  const int n = samplesPerAxis;
  const double weight = 1.0 / double(n * n);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Piece piece{pts[i], pts[i + 1], jointNormal(i), jointNormal(i + 1),
                      0.5 * (ptsArc[i] + ptsArc[i + 1]) >= tipStart ? spec.tipMuPerMm : spec.muPerMm};
    if (piece.muPerMm <= 0.0) continue;
    // Pixel box of the piece: its projected end points plus the tube radius at the larger
    // magnification (f / depth), plus margin for the mitre overhang and the pixel aperture.
    const geometry::ProjectedPoint pa = project(g, piece.a), pb = project(g, piece.b);
    if (!pa.inFront() || !pb.inFront()) continue;
    const double mag = g.focalLengthMm / std::min(pa.depthMm, pb.depthMm);
    const double marginPx = 2.0 * radius * mag / std::min(g.pixelPitchMm.x, g.pixelPitchMm.y) + 1.5;
    const int u0 = std::max(0, int(std::floor(std::min(pa.pixel.x, pb.pixel.x) - marginPx)));
    const int u1 = std::min(g.widthPx - 1, int(std::ceil(std::max(pa.pixel.x, pb.pixel.x) + marginPx)));
    const int v0 = std::max(0, int(std::floor(std::min(pa.pixel.y, pb.pixel.y) - marginPx)));
    const int v1 = std::min(g.heightPx - 1, int(std::ceil(std::max(pa.pixel.y, pb.pixel.y) + marginPx)));
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        double chord = 0.0;
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const Vec2 at(u + (sx + 0.5) / n - 0.5, v + (sy + 0.5) / n - 0.5);
            const geometry::Ray ray = pixelRay(g, at);
            chord += chordThroughPiece(ray.originMm, ray.direction, piece.a, piece.b, radius, piece.startNormal,
                                       piece.endNormal);
          }
        if (chord > 0.0) depth.at(u, v) += float(piece.muPerMm * chord * weight);
      }
  }
  return {};
}

}  // namespace af::fluoro

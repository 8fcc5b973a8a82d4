// Signed distances (mm, negative inside) of the analytic shapes the anatomy is built from, and
// the partial-volume coverage derived from them. Exact distances are not needed: near a surface
// the first-order estimate f / |grad f| is accurate to second order, which is what the soft edge
// and the inside test (distance < 0 at the voxel centre) depend on.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/math.h"

namespace af::sim {

struct Ellipsoid {
  Vec3 centerMm{0.0};
  Vec3 semiAxesMm{1.0};  // along world x, y, z
};

// First-order distance k0 (k0 - 1) / k1 with k0 = |q / a|, k1 = |q / a^2| (exact on the axes and
// for a sphere; the sign is exact everywhere because it is the sign of k0 - 1).
inline double signedDistance(const Ellipsoid& e, const Vec3& pMm) {
  const Vec3 q = pMm - e.centerMm;
  const Vec3 qa = q / e.semiAxesMm;
  const double k0 = glm::length(qa);
  const double k1 = glm::length(qa / e.semiAxesMm);
  if (k1 == 0.0) return -std::min(e.semiAxesMm.x, std::min(e.semiAxesMm.y, e.semiAxesMm.z));
  return k0 * (k0 - 1.0) / k1;
}

// Semi-infinite elliptic cylinder along z, closed at zTopMm (the neck below the head).
struct NeckCylinder {
  Vec2 centerMm{0.0};     // (x, y)
  Vec2 semiAxesMm{1.0};   // (x, y)
  double zTopMm = 0.0;
};

inline double signedDistance(const NeckCylinder& c, const Vec3& pMm) {
  const Vec2 qa = (Vec2(pMm.x, pMm.y) - c.centerMm) / c.semiAxesMm;
  const double k0 = glm::length(qa), k1 = glm::length(qa / c.semiAxesMm);
  const double radial = k1 == 0.0 ? -std::min(c.semiAxesMm.x, c.semiAxesMm.y) : k0 * (k0 - 1.0) / k1;
  return std::max(radial, pMm.z - c.zTopMm);  // intersection of the cylinder and the half space
}

// Tube piece between two centreline points with linearly varying radius. Projecting on the axis
// and subtracting the interpolated radius is exact for constant radius (a capsule) and within
// (ra - rb)^2 / (2 length) of exact for the slight taper between neighbouring points.
inline double signedDistanceTaperedCapsule(const Vec3& pMm, const Vec3& aMm, const Vec3& bMm,
                                           double raMm, double rbMm) {
  const Vec3 ab = bMm - aMm, ap = pMm - aMm;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(ap, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(ap - t * ab) - (raMm + t * (rbMm - raMm));
}

// Fraction of a voxel of width footprintMm inside a surface at signed distance d from its centre:
// the box-filtered step along the surface normal, exact for a plane facing a voxel face.
// footprint 0 gives the hard inside test (1 for d < 0).
inline double coverage(double distanceMm, double footprintMm) {
  if (footprintMm <= 0.0) return distanceMm < 0.0 ? 1.0 : 0.0;
  return std::clamp(0.5 - distanceMm / footprintMm, 0.0, 1.0);
}

}  // namespace af::sim

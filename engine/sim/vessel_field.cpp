#include "sim/vessel_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/shapes.h"

namespace af::sim {

namespace {

VesselLabel labelOf(VesselKind kind) {
  switch (kind) {
    case VesselKind::Artery: return VesselLabel::Artery;
    case VesselKind::Vein: return VesselLabel::Vein;
    case VesselKind::Nidus: return VesselLabel::Nidus;
  }
  return VesselLabel::Artery;
}

VesselPrimitive makePrimitive(const Vec3& a, const Vec3& b, double ra, double rb, VesselLabel label) {
  VesselPrimitive p{a, b, ra, rb, 0.5 * (a + b), 0.5 * glm::length(b - a) + std::max(ra, rb), label};
  return p;
}

}  // namespace

VesselField::VesselField(const VesselTree& tree, double marginMm) : marginMm_(std::max(0.0, marginMm)) {
  for (const VesselSegment& s : tree.segments)
    for (size_t i = 0; i + 1 < s.pointsMm.size(); ++i)
      primitives_.push_back(makePrimitive(s.pointsMm[i], s.pointsMm[i + 1], s.radiiMm[i], s.radiiMm[i + 1],
                                          labelOf(s.kind)));
  if (tree.aneurysm.radiusMm > 0.0)
    primitives_.push_back(makePrimitive(tree.aneurysm.centerMm, tree.aneurysm.centerMm, tree.aneurysm.radiusMm,
                                        tree.aneurysm.radiusMm, VesselLabel::Aneurysm));
  if (primitives_.empty()) return;

  // Cells a little larger than the reach of a piece keep each piece in a few dozen cells at
  // fine spacing and stop the lists from exploding at coarse spacing (large margins).
  cellMm_ = std::max(2.5, 1.5 * marginMm_);
  Vec3 lo(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const VesselPrimitive& p : primitives_) {
    lo = glm::min(lo, p.boundCenterMm - Vec3(p.boundRadiusMm + marginMm_));
    hi = glm::max(hi, p.boundCenterMm + Vec3(p.boundRadiusMm + marginMm_));
  }
  originMm_ = lo;
  nx_ = int64_t(std::floor((hi.x - lo.x) / cellMm_)) + 1;
  ny_ = int64_t(std::floor((hi.y - lo.y) / cellMm_)) + 1;
  nz_ = int64_t(std::floor((hi.z - lo.z) / cellMm_)) + 1;

  // Each piece goes into every cell its axis-aligned box (grown by radius + margin) touches.
  auto cellRange = [&](const VesselPrimitive& p, int64_t r0[3], int64_t r1[3]) {
    const Vec3 bmin = glm::min(p.aMm, p.bMm) - Vec3(std::max(p.raMm, p.rbMm) + marginMm_);
    const Vec3 bmax = glm::max(p.aMm, p.bMm) + Vec3(std::max(p.raMm, p.rbMm) + marginMm_);
    const int64_t n[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) {
      r0[a] = std::clamp(int64_t(std::floor((bmin[a] - originMm_[a]) / cellMm_)), int64_t(0), n[a] - 1);
      r1[a] = std::clamp(int64_t(std::floor((bmax[a] - originMm_[a]) / cellMm_)), int64_t(0), n[a] - 1);
    }
  };
  const size_t cellCount = size_t(nx_ * ny_ * nz_);
  std::vector<uint32_t> counts(cellCount + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      cellStart_.assign(cellCount + 1, 0);
      for (size_t c = 0; c < cellCount; ++c) cellStart_[c + 1] = cellStart_[c] + counts[c];
      cellItems_.assign(cellStart_[cellCount], 0);
      std::fill(counts.begin(), counts.end(), 0);
    }
    for (size_t pi = 0; pi < primitives_.size(); ++pi) {
      int64_t r0[3], r1[3];
      cellRange(primitives_[pi], r0, r1);
      for (int64_t z = r0[2]; z <= r1[2]; ++z)
        for (int64_t y = r0[1]; y <= r1[1]; ++y)
          for (int64_t x = r0[0]; x <= r1[0]; ++x) {
            const size_t c = size_t(x + nx_ * (y + ny_ * z));
            if (pass == 1) cellItems_[cellStart_[c] + counts[c]] = uint32_t(pi);
            ++counts[c];
          }
    }
  }
}

VesselHit VesselField::nearest(const Vec3& p) const {
  VesselHit hit{std::numeric_limits<double>::infinity(), VesselLabel::None};
  if (cellStart_.empty()) return hit;
  const Vec3 q = (p - originMm_) / cellMm_;
  if (!(q.x >= 0.0 && q.y >= 0.0 && q.z >= 0.0)) return hit;  // also rejects NaN
  const int64_t x = int64_t(q.x), y = int64_t(q.y), z = int64_t(q.z);
  if (x >= nx_ || y >= ny_ || z >= nz_) return hit;
  const size_t c = size_t(x + nx_ * (y + ny_ * z));
  for (uint32_t k = cellStart_[c]; k < cellStart_[c + 1]; ++k) {
    const VesselPrimitive& prim = primitives_[cellItems_[k]];
    // Only distances below min(best, margin) matter; the bounding sphere rejects most pieces
    // without a square root (limit <= 0: the piece cannot beat a point this deep in another).
    const double limit = std::min(hit.distanceMm, marginMm_) + prim.boundRadiusMm;
    const Vec3 dc = p - prim.boundCenterMm;
    if (limit <= 0.0 || glm::dot(dc, dc) >= limit * limit) continue;
    const double d = signedDistanceTaperedCapsule(p, prim.aMm, prim.bMm, prim.raMm, prim.rbMm);
    if (d < hit.distanceMm) hit = {d, prim.label};
  }
  return hit;
}

}  // namespace af::sim

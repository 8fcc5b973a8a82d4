// Signed distance to the union of all vessel tubes and the aneurysm, with a uniform grid of
// cells so that a voxel only tests the tube pieces near it. Built per generated volume, because
// the soft-edge footprint (and so the distance range that must be exact) depends on the spacing.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/tissue.h"
#include "sim/vessel_tree.h"

namespace af::sim {

// One tube piece between neighbouring centreline points, or the aneurysm sphere (a == b).
struct VesselPrimitive {
  Vec3 aMm{0.0}, bMm{0.0};
  double raMm = 0.0, rbMm = 0.0;
  Vec3 boundCenterMm{0.0};
  double boundRadiusMm = 0.0;  // bounding sphere of the whole piece, for a cheap rejection
  VesselLabel label = VesselLabel::Artery;
};

struct VesselHit {
  double distanceMm;  // signed, negative inside a vessel
  VesselLabel label;  // of the piece the point is deepest in (nearest to, outside); None if far
};

class VesselField {
 public:
  VesselField() = default;
  // marginMm: distances up to this value are exact; farther points may report +inf.
  VesselField(const VesselTree& tree, double marginMm);

  // Exact (to the tapered-capsule approximation) when the true distance is <= marginMm;
  // otherwise some value > marginMm (+inf with label None when no piece is near).
  VesselHit nearest(const Vec3& pMm) const;

  double marginMm() const { return marginMm_; }
  size_t primitiveCount() const { return primitives_.size(); }

 private:
  std::vector<VesselPrimitive> primitives_;
  double marginMm_ = 0.0;
  Vec3 originMm_{0.0};
  double cellMm_ = 1.0;
  int64_t nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<uint32_t> cellStart_;  // CSR: cell c owns cellItems_[cellStart_[c] .. cellStart_[c+1])
  std::vector<uint32_t> cellItems_;
};

}  // namespace af::sim

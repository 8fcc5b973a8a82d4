// The route a guidewire takes through a vessel tree: the centreline polyline from the trunk's
// root (where the wire enters the field, low in the neck) to a distal target, with its arc
// length, so that "inserted length" maps to a tip position and the wire behind it.
//
// The wire is modelled as lying on the centreline. A real wire hugs the outer wall of bends; at
// the <= 3 mm vessel radii of the phantom the difference is below the projected vessel width,
// which is what a test of "the wire shows up along the projected centreline" can resolve.
#pragma once

#include <string>
#include <vector>

#include "core/math.h"
#include "core/result.h"
#include "sim/vessel_tree.h"

namespace af::fluoro {

enum class VesselTarget {
  AvmFeeder,  // trunk -> branches -> the AVM's feeder artery, ending at the nidus entry
  Aneurysm,   // trunk up to the aneurysm's neck, then into the sac's centre (coiling access)
};

const char* vesselTargetName(VesselTarget target);  // "avm", "aneurysm"
Result<VesselTarget> vesselTargetFromName(const std::string& name);

struct GuidewirePath {
  std::vector<Vec3> pointsMm;       // world mm, root first; consecutive points distinct
  std::vector<double> arcLengthMm;  // cumulative, arcLengthMm[0] = 0

  double lengthMm() const { return arcLengthMm.empty() ? 0.0 : arcLengthMm.back(); }
  // The point at arc length s (clamped to [0, length]), linear between centreline points.
  Vec3 pointAt(double sMm) const;
  // The wire when `insertedMm` of it lies along the path: the points from the root up to the
  // tip, ending exactly at pointAt(insertedMm). At least two points when insertedMm > 0.
  std::vector<Vec3> inserted(double insertedMm) const;
};

// Builds the path from the polyline (drops repeated points, fills the arc length).
// InvalidArgument when fewer than two distinct points remain or a point is not finite.
Result<GuidewirePath> makeGuidewirePath(const std::vector<Vec3>& pointsMm);

// The root-to-target route through a phantom vessel tree (fixed world), found by walking the
// parent links from the target segment up to its root: exact joins, since a child's first point
// is bit-identical to its parent's point at parentPointIndex.
Result<GuidewirePath> guidewirePathTo(const sim::VesselTree& tree, VesselTarget target);
// The route to the last point of any segment (artery branches; a root-only vein is its own path).
Result<GuidewirePath> guidewirePathToSegmentEnd(const sim::VesselTree& tree, int segment);

// The path in another world (e.g. a CT placed under movingFromFixed): points mapped by aFromB.
GuidewirePath transformPath(const GuidewirePath& path, const Mat4& aFromB);

}  // namespace af::fluoro

// The vascular part of the shared anatomy, in the fixed world (RAS mm): a carotid-like trunk
// entering from inferior through the neck, a recursively branching arterial tree, a saccular
// aneurysm on the trunk and an arteriovenous malformation (feeder artery, nidus of tortuous
// small vessels, draining vein). The layout is drawn from `anatomySeed`; the same seed gives the
// same tree bit for bit.
//
// Connectivity is exact by construction: a segment's first point is bit-identical to
// parent.pointsMm[parentPointIndex]. Nidus vessels all start at the feeder's last point and end
// at the draining vein's first point (the vein is a root, parent -1, reached through the nidus).
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "sim/head_anatomy.h"

namespace af::sim {

enum class VesselKind : uint8_t { Artery, Vein, Nidus };

struct VesselSegment {
  std::vector<Vec3> pointsMm;   // centreline, <= kCentrelineStepMm apart (nidus: half), >= 2 points
  std::vector<double> radiiMm;  // tube radius at each point, in [kMinVesselRadiusMm, kMaxVesselRadiusMm]
  int parent = -1;              // index into VesselTree::segments, -1 for a root
  int parentPointIndex = -1;    // the parent's point this segment starts at
  int generation = 0;           // 0 for the trunk, parent's + 1 for a branch
  VesselKind kind = VesselKind::Artery;
};

struct Aneurysm {
  Vec3 centerMm{0.0};
  double radiusMm = 0.0;  // 3.5 to 4.5 mm
  int segment = 0;        // the vessel it sits on (the trunk) and the neck's point on it
  int pointIndex = 0;
};

struct Nidus {
  Vec3 centerMm{0.0};
  double radiusMm = 0.0;      // nidus vessels' control points lie within 0.75 of this radius
  int feederSegment = -1;     // artery ending at the nidus entry point
  int drainSegment = -1;      // vein starting at the nidus exit point
  int firstVesselSegment = -1, vesselCount = 0;  // the nidus vessels, contiguous in segments
};

struct VesselTree {
  std::vector<VesselSegment> segments;  // segment 0 is the trunk; parents precede children
  Aneurysm aneurysm;
  Nidus nidus;
};

constexpr double kCentrelineStepMm = 0.6;
constexpr double kMinVesselRadiusMm = 0.5;
constexpr double kMaxVesselRadiusMm = 3.0;

VesselTree generateVesselTree(const HeadGeometry& head, uint64_t anatomySeed);

}  // namespace af::sim

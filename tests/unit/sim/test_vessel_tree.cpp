#include <catch2/catch.hpp>

#include <algorithm>

#include "sim/anatomy.h"

using namespace af;
using namespace af::sim;

namespace {

bool sameTree(const VesselTree& a, const VesselTree& b) {
  if (a.segments.size() != b.segments.size()) return false;
  for (size_t i = 0; i < a.segments.size(); ++i)
    if (a.segments[i].pointsMm != b.segments[i].pointsMm || a.segments[i].radiiMm != b.segments[i].radiiMm ||
        a.segments[i].parent != b.segments[i].parent)
      return false;
  return a.aneurysm.centerMm == b.aneurysm.centerMm && a.aneurysm.radiusMm == b.aneurysm.radiusMm;
}

}  // namespace

TEST_CASE("the vessel tree is a pure function of the anatomy seed", "[sim][vessels]") {
  const HeadGeometry& h = headGeometry();
  CHECK(sameTree(generateVesselTree(h, 1), generateVesselTree(h, 1)));
  CHECK_FALSE(sameTree(generateVesselTree(h, 1), generateVesselTree(h, 2)));
}

TEST_CASE("vessel radii span 0.5 to 3 mm and the tree branches deeply", "[sim][vessels]") {
  for (uint64_t seed : {1ull, 2ull, 3ull, 12345ull}) {
    const VesselTree t = generateVesselTree(headGeometry(), seed);
    INFO("anatomy seed " << seed << ", " << t.segments.size() << " segments");
    double rMin = 1e9, rMax = 0.0;
    int maxGeneration = 0;
    for (const VesselSegment& s : t.segments) {
      REQUIRE(s.pointsMm.size() >= 2);
      REQUIRE(s.radiiMm.size() == s.pointsMm.size());
      for (double r : s.radiiMm) rMin = std::min(rMin, r), rMax = std::max(rMax, r);
      maxGeneration = std::max(maxGeneration, s.generation);
    }
    CHECK(rMin >= kMinVesselRadiusMm);
    CHECK(rMin <= 0.55);
    CHECK(rMax <= kMaxVesselRadiusMm);
    CHECK(rMax == Approx(3.0));
    CHECK(t.segments.size() >= 100);
    CHECK(maxGeneration >= 5);
  }
}

TEST_CASE("every segment starts exactly on its parent and points are finely spaced", "[sim][vessels]") {
  const VesselTree t = generateVesselTree(headGeometry(), 1);
  for (size_t i = 0; i < t.segments.size(); ++i) {
    const VesselSegment& s = t.segments[i];
    for (size_t p = 1; p < s.pointsMm.size(); ++p)
      REQUIRE(glm::length(s.pointsMm[p] - s.pointsMm[p - 1]) <= kCentrelineStepMm + 1e-9);
    if (s.parent < 0) continue;
    REQUIRE(s.parent < int(i));
    const VesselSegment& parent = t.segments[size_t(s.parent)];
    REQUIRE(s.parentPointIndex >= 0);
    REQUIRE(s.parentPointIndex < int(parent.pointsMm.size()));
    REQUIRE(s.pointsMm.front() == parent.pointsMm[size_t(s.parentPointIndex)]);
    REQUIRE(s.generation == parent.generation + 1);
  }
  // Only the trunk and the AVM's draining vein are roots.
  int roots = 0;
  for (const VesselSegment& s : t.segments) roots += s.parent < 0;
  CHECK(roots == 2);
  CHECK(t.segments[0].parent == -1);
  CHECK(t.segments[0].pointsMm.front().z < -102.4);  // enters through the bottom face
}

TEST_CASE("branches stay inside the brain and clear of the aneurysm and the nidus", "[sim][vessels]") {
  const HeadGeometry& h = headGeometry();
  const VesselTree t = generateVesselTree(h, 1);
  const int feeder = t.nidus.feederSegment;
  for (size_t i = 1; i < t.segments.size(); ++i) {
    const VesselSegment& s = t.segments[i];
    if (s.kind != VesselKind::Artery || int(i) == feeder) continue;
    for (const Vec3& p : s.pointsMm) {
      REQUIRE(signedDistance(h.greyMatter, p) < 0.0);
      REQUIRE(glm::length(p - t.nidus.centerMm) > t.nidus.radiusMm);
      REQUIRE(glm::length(p - t.aneurysm.centerMm) > t.aneurysm.radiusMm);
    }
  }
}

TEST_CASE("the aneurysm sits on the trunk with an open neck", "[sim][vessels]") {
  const HeadGeometry& h = headGeometry();
  const VesselTree t = generateVesselTree(h, 1);
  const Aneurysm& a = t.aneurysm;
  CHECK(a.radiusMm >= 3.5);
  CHECK(a.radiusMm <= 4.5);
  REQUIRE(a.segment == 0);
  const VesselSegment& trunk = t.segments[0];
  const Vec3 neck = trunk.pointsMm[size_t(a.pointIndex)];
  const double axisDist = glm::length(a.centerMm - neck);
  // The sphere reaches into the lumen but does not contain the vessel axis.
  CHECK(axisDist - a.radiusMm < trunk.radiiMm[size_t(a.pointIndex)]);
  CHECK(axisDist > a.radiusMm);
  CHECK(signedDistance(h.intracranial, a.centerMm) < -a.radiusMm);
}

TEST_CASE("the AVM is fed by an artery, tangled in the nidus and drained by a vein", "[sim][vessels]") {
  const HeadGeometry& h = headGeometry();
  const VesselTree t = generateVesselTree(h, 1);
  const Nidus& n = t.nidus;
  REQUIRE(n.feederSegment > 0);
  REQUIRE(n.drainSegment > 0);
  REQUIRE(n.vesselCount >= 20);
  const VesselSegment& feeder = t.segments[size_t(n.feederSegment)];
  const VesselSegment& vein = t.segments[size_t(n.drainSegment)];
  CHECK(feeder.kind == VesselKind::Artery);
  CHECK(vein.kind == VesselKind::Vein);
  CHECK(glm::length(feeder.pointsMm.back() - n.centerMm) < n.radiusMm);
  CHECK(signedDistance(h.intracranial, vein.pointsMm.back()) < 0.0);
  CHECK(signedDistance(h.intracranial, n.centerMm) < -n.radiusMm);
  for (int v = 0; v < n.vesselCount; ++v) {
    const VesselSegment& s = t.segments[size_t(n.firstVesselSegment + v)];
    REQUIRE(s.kind == VesselKind::Nidus);
    REQUIRE(s.parent == n.feederSegment);
    REQUIRE(s.pointsMm.front() == feeder.pointsMm.back());
    REQUIRE(s.pointsMm.back() == vein.pointsMm.front());
    // Tortuous: much longer than the straight entry-exit line, and confined to the nidus.
    double length = 0.0;
    for (size_t p = 0; p < s.pointsMm.size(); ++p) {
      REQUIRE(glm::length(s.pointsMm[p] - n.centerMm) < 1.2 * n.radiusMm);
      if (p > 0) length += glm::length(s.pointsMm[p] - s.pointsMm[p - 1]);
    }
    CHECK(length > 2.0 * glm::length(s.pointsMm.back() - s.pointsMm.front()));
    for (double r : s.radiiMm) REQUIRE((r >= 0.5 && r <= 0.7));
  }
}

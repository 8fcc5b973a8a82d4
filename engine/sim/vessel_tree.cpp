#include "sim/vessel_tree.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "sim/curves.h"
#include "sim/rng.h"

namespace af::sim {

namespace {

constexpr int kMaxTreeSegments = 320;  // breadth-first, so the cap trims the finest generation
constexpr int kGrowthAttempts = 16;
constexpr int kNidusVessels = 24;
constexpr double kNidusRadiusMm = 9.0;
// Left parietal, posterior and superior; far from the tumour (left frontal) and the trunk.
const Vec3 kNidusCenterMm(-30.0, -40.0, 25.0);
// Near the superior sagittal sinus, inside the grey matter surface by about 1 mm.
const Vec3 kDrainEndMm(-2.0, -40.0, 60.0);

Vec3 randomPerpendicular(SplitMix64& rng, const Vec3& dir) {
  for (;;) {
    const Vec3 u = glm::cross(dir, rng.unitVector());
    const double len = glm::length(u);
    if (len > 0.1) return u / len;
  }
}

// Tilts dir by angleRad towards a random perpendicular direction.
Vec3 perturb(SplitMix64& rng, const Vec3& dir, double angleRad) {
  return std::cos(angleRad) * dir + std::sin(angleRad) * randomPerpendicular(rng, dir);
}

std::vector<double> linearRadii(size_t n, double startMm, double endMm) {
  std::vector<double> r(n);
  for (size_t i = 0; i < n; ++i)
    r[i] = std::clamp(startMm + (endMm - startMm) * double(i) / double(n - 1), kMinVesselRadiusMm,
                      kMaxVesselRadiusMm);
  return r;
}

Vec3 tangentAt(const VesselSegment& s, size_t i) {
  const size_t a = i > 0 ? i - 1 : 0, b = std::min(i + 1, s.pointsMm.size() - 1);
  return glm::normalize(s.pointsMm[b] - s.pointsMm[a]);
}

struct Growth {
  int parent;
  Vec3 dir;
  double radiusMm;
};

class TreeBuilder {
 public:
  TreeBuilder(const HeadGeometry& head, uint64_t seed) : head_(head), rng_(seed) {}

  VesselTree build() {
    addTrunk();
    addAneurysm();
    growBranches();
    addAvm();
    return std::move(tree_);
  }

 private:
  // Internal carotid-like: rises through the neck from below the field of view, makes a
  // siphon-like anterior loop at the skull base, ends intracranially pointing superior.
  void addTrunk() {
    const std::vector<Vec3> control = {{16, 6, -106}, {16, 4, -80}, {16, 2, -58}, {17, 6, -44},
                                       {17, 16, -38}, {16, 18, -28}, {15, 10, -20}, {14, 6, -12}};
    VesselSegment trunk;
    trunk.pointsMm = sampleCatmullRom(control, kCentrelineStepMm);
    trunk.radiiMm = linearRadii(trunk.pointsMm.size(), 3.0, 2.6);
    tree_.segments.push_back(std::move(trunk));
  }

  // Saccular aneurysm on the side of the trunk's siphon. The centre sits r + 0.6 R off the axis,
  // so the sphere overlaps the lumen (a neck about 1.6 R wide) without swallowing the vessel.
  void addAneurysm() {
    const VesselSegment& trunk = tree_.segments[0];
    Aneurysm& a = tree_.aneurysm;
    a.segment = 0;
    a.pointIndex = int(double(trunk.pointsMm.size() - 1) * 0.8);
    a.radiusMm = rng_.uniform(3.5, 4.5);
    const Vec3 side = randomPerpendicular(rng_, tangentAt(trunk, size_t(a.pointIndex)));
    a.centerMm = trunk.pointsMm[size_t(a.pointIndex)] + side * (trunk.radiiMm[size_t(a.pointIndex)] + 0.6 * a.radiusMm);
  }

  // Branches must stay inside the brain (grey matter surface, 2 mm margin plus their radius)
  // and clear of the aneurysm and of the nidus, so each structure's ground truth is unambiguous.
  bool allowed(const Vec3& p, double radiusMm) const {
    if (signedDistance(head_.greyMatter, p) > -(2.0 + radiusMm)) return false;
    if (glm::length(p - tree_.aneurysm.centerMm) < tree_.aneurysm.radiusMm + radiusMm + 1.5) return false;
    return glm::length(p - kNidusCenterMm) > kNidusRadiusMm + radiusMm + 2.0;
  }

  void addChildren(std::deque<Growth>& queue, int parent) {
    const VesselSegment& s = tree_.segments[size_t(parent)];
    const double r = s.radiiMm.back();
    const Vec3 dir = tangentAt(s, s.pointsMm.size() - 1);
    // Murray's law r^3 = r1^3 + r2^3 with an asymmetric split; the larger child turns less.
    const double a = rng_.uniform(0.79, 0.88), b = std::cbrt(1.0 - a * a * a);
    const double theta1 = degToRad(rng_.uniform(10.0, 30.0)), theta2 = degToRad(rng_.uniform(35.0, 65.0));
    const Vec3 u = randomPerpendicular(rng_, dir);
    const Vec3 d1 = std::cos(theta1) * dir + std::sin(theta1) * u;
    const Vec3 d2 = std::cos(theta2) * dir - std::sin(theta2) * u;
    for (auto [ratio, d] : {std::pair{a, d1}, std::pair{b, d2}}) {
      const double rc = r * ratio;
      if (rc < 0.9 * kMinVesselRadiusMm) continue;  // too fine for the phantom: end the branch
      queue.push_back({parent, d, std::max(rc, kMinVesselRadiusMm)});
    }
  }

  void growBranches() {
    std::deque<Growth> queue;
    addChildren(queue, 0);
    while (!queue.empty() && int(tree_.segments.size()) < kMaxTreeSegments) {
      const Growth g = queue.front();
      queue.pop_front();
      const VesselSegment& parent = tree_.segments[size_t(g.parent)];
      const Vec3 start = parent.pointsMm.back();
      const double baseLength = (6.0 + 9.0 * g.radiusMm) * rng_.uniform(0.8, 1.2);
      const double endRadius = std::max(kMinVesselRadiusMm, 0.98 * g.radiusMm);
      for (int attempt = 0; attempt < kGrowthAttempts; ++attempt) {
        // Later attempts turn harder and grow shorter, to find a way along the brain's surface.
        const double length = baseLength * std::pow(0.93, attempt);
        const Vec3 chord = perturb(rng_, g.dir, degToRad(rng_.uniform(0.0, 20.0 + 5.0 * attempt)));
        const Vec3 end = start + chord * length;
        const Vec3 endTangent = perturb(rng_, chord, degToRad(rng_.uniform(0.0, 25.0)));
        std::vector<Vec3> pts = sampleCubicBezier(start, start + g.dir * (length / 3.0),
                                                  end - endTangent * (length / 3.0), end, kCentrelineStepMm);
        // The first few points overlap the parent's tube; only the rest must be in free space.
        bool ok = true;
        for (size_t i = 0; i < pts.size() && ok; ++i)
          if (double(i) * kCentrelineStepMm > parent.radiiMm.back() + 1.0) ok = allowed(pts[i], g.radiusMm);
        if (!ok) continue;
        VesselSegment s;
        s.radiiMm = linearRadii(pts.size(), g.radiusMm, endRadius);
        s.pointsMm = std::move(pts);
        s.parent = g.parent;
        s.parentPointIndex = int(parent.pointsMm.size()) - 1;
        s.generation = parent.generation + 1;
        tree_.segments.push_back(std::move(s));
        if (endRadius > kMinVesselRadiusMm) addChildren(queue, int(tree_.segments.size()) - 1);
        break;
      }
    }
  }

  // Arteriovenous malformation: the feeder branches off the nearest suitable artery point below
  // the nidus, the nidus vessels wander through the nidus ball between an entry and an exit
  // point, and the vein drains from the exit towards the superior sagittal sinus.
  void addAvm() {
    Nidus& n = tree_.nidus;
    n.centerMm = kNidusCenterMm;
    n.radiusMm = kNidusRadiusMm;
    const Vec3 up = glm::normalize(kDrainEndMm - n.centerMm);
    const Vec3 target = n.centerMm - 25.0 * up;
    int bestSeg = 0;
    size_t bestPoint = 0;
    double bestDist = std::numeric_limits<double>::infinity();
    for (size_t si = 1; si < tree_.segments.size(); ++si) {
      const VesselSegment& s = tree_.segments[si];
      for (size_t pi = 0; pi < s.pointsMm.size(); ++pi) {
        if (s.radiiMm[pi] < 1.0 || s.radiiMm[pi] > 2.4) continue;
        const double d = glm::length(s.pointsMm[pi] - target);
        if (d < bestDist) bestDist = d, bestSeg = int(si), bestPoint = pi;
      }
    }
    const VesselSegment& parent = tree_.segments[size_t(bestSeg)];
    const Vec3 start = parent.pointsMm[bestPoint];
    const Vec3 inward = glm::normalize(start - n.centerMm);
    const Vec3 entry = n.centerMm + 0.85 * n.radiusMm * inward;
    const double len = glm::length(entry - start);
    VesselSegment feeder;
    feeder.pointsMm = sampleCubicBezier(start, start + tangentAt(parent, bestPoint) * (len / 3.0),
                                        entry + inward * (len / 3.0), entry, kCentrelineStepMm);
    const double r0 = std::min(1.4, parent.radiiMm[bestPoint]);
    feeder.radiiMm = linearRadii(feeder.pointsMm.size(), r0, 0.85 * r0);
    feeder.parent = bestSeg;
    feeder.parentPointIndex = int(bestPoint);
    feeder.generation = parent.generation + 1;
    n.feederSegment = int(tree_.segments.size());
    tree_.segments.push_back(std::move(feeder));

    const Vec3 exit = n.centerMm + 0.85 * n.radiusMm * up;
    n.firstVesselSegment = int(tree_.segments.size());
    n.vesselCount = kNidusVessels;
    for (int v = 0; v < kNidusVessels; ++v) {
      std::vector<Vec3> control = {entry};
      for (int c = 0; c < 4; ++c) control.push_back(n.centerMm + rng_.pointInBall(0.75 * n.radiusMm));
      control.push_back(exit);
      VesselSegment s;
      s.pointsMm = sampleCatmullRom(control, 0.5 * kCentrelineStepMm);  // tortuous: finer steps
      s.radiiMm.assign(s.pointsMm.size(), rng_.uniform(0.5, 0.7));
      s.parent = n.feederSegment;
      s.parentPointIndex = int(tree_.segments[size_t(n.feederSegment)].pointsMm.size()) - 1;
      s.generation = tree_.segments[size_t(n.feederSegment)].generation + 1;
      s.kind = VesselKind::Nidus;
      tree_.segments.push_back(std::move(s));
    }

    const double veinLen = glm::length(kDrainEndMm - exit);
    VesselSegment vein;
    vein.pointsMm = sampleCubicBezier(exit, exit + up * (veinLen / 3.0),
                                      kDrainEndMm - Vec3(0.0, 0.0, veinLen / 3.0), kDrainEndMm,
                                      kCentrelineStepMm);
    vein.radiiMm = linearRadii(vein.pointsMm.size(), 1.2, 2.5);  // arterialised veins dilate
    vein.kind = VesselKind::Vein;
    n.drainSegment = int(tree_.segments.size());
    tree_.segments.push_back(std::move(vein));
  }

  const HeadGeometry& head_;
  SplitMix64 rng_;
  VesselTree tree_;
};

}  // namespace

VesselTree generateVesselTree(const HeadGeometry& head, uint64_t anatomySeed) {
  return TreeBuilder(head, anatomySeed).build();
}

}  // namespace af::sim

// Thin vessels for the centrelines (analysis/thin_vessels.h) against a closed-form phantom: a
// trunk and a branch of 0.8 voxel radius blurred by a point spread of 1 voxel (27 % peak
// contrast, under the 30 % selection) with 3 % noise. The branch's ridge joins the labels, the
// background and the trunk's partial-volume edge do not, for any thread count.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/thin_vessels.h"
#include "segmentation/vessel_pipeline.h"
#include "unit/analysis/tube_phantom.h"

using namespace af;
using namespace af::test;

namespace {

constexpr double kSpacing = 0.5, kTrunkRadius = 2.0, kBranchRadius = 0.4;

struct ThinCase {
  TubePhantomSpec spec;
  std::vector<Vec3> trunk, branch;
  Volume volume;
  seg::VesselSegmentation selection;
};

const ThinCase& thinCase() {
  static const ThinCase c = [] {
    ThinCase t;
    t.spec.dims = Dims3{80, 56, 30};
    t.spec.spacingMm = kSpacing;
    t.spec.psfSigmaVoxels = 1.0;
    t.spec.noiseSigma = 30.0;  // 3 % of the contrast
    t.trunk = arcPolyline(Vec3(-2.0, 7.0, 7.3), Vec3(1, 0, 0), Vec3(0, 1, 0), 44.0, 0.0, 0.5);
    t.branch = arcPolyline(Vec3(19.1, 7.0, 7.3), Vec3(0, 1, 0.05), Vec3(1, 0, 0), 18.0, 0.0, 0.25);
    t.spec.tubes.push_back({t.trunk, std::vector<double>(t.trunk.size(), kTrunkRadius)});
    t.spec.tubes.push_back({t.branch, std::vector<double>(t.branch.size(), kBranchRadius)});
    t.volume = makeTubePhantom(t.spec);
    seg::VesselSegmentationOptions so;
    so.thresholds.selectionFraction = 0.3;  // the vessel analysis's selection
    so.buildMesh = false;
    auto s = seg::segmentVessels(t.volume, so);
    REQUIRE(s.ok());
    t.selection = std::move(s).value();
    return t;
  }();
  return c;
}

// Share of the branch's axis points, past the trunk's edge and short of its free end, with a
// label voxel within one voxel.
double branchCoverage(const ThinCase& c, const Volume& labels) {
  int considered = 0, covered = 0;
  for (const Vec3& q : c.branch) {
    if (q.y - c.trunk.front().y < kTrunkRadius + 2.0 * kSpacing || glm::length(q - c.branch.back()) < 2.0 * kSpacing) continue;
    ++considered;
    const Vec3 v = q / kSpacing;
    bool hit = false;
    for (int64_t k = int64_t(std::floor(v.z)) - 1; k <= int64_t(std::ceil(v.z)) + 1 && !hit; ++k)
      for (int64_t j = int64_t(std::floor(v.y)) - 1; j <= int64_t(std::ceil(v.y)) + 1 && !hit; ++j)
        for (int64_t i = int64_t(std::floor(v.x)) - 1; i <= int64_t(std::ceil(v.x)) + 1 && !hit; ++i)
          hit = glm::length(Vec3(double(i), double(j), double(k)) - v) <= 1.0 && labels.storedAt(labels.index(i, j, k)) != 0.0;
    covered += hit;
  }
  REQUIRE(considered > 40);
  return double(covered) / double(considered);
}

}  // namespace

TEST_CASE("a thin vessel under the selection joins the labels along its ridge, the background and the trunk's edge do not",
          "[analysis][thin]") {
  const ThinCase& c = thinCase();
  const Volume& selected = c.selection.hysteresis.labels;
  // The premise: the selection misses the branch.
  const double before = branchCoverage(c, selected);
  INFO("branch axis points with a selected voxel within a voxel: " << before);
  CHECK(before < 0.2);

  auto t = analysis::addThinVessels(c.selection.wallField, selected, {});
  REQUIRE(t.ok());
  const double after = branchCoverage(c, t->labels);
  INFO("after: " << after << "; " << t->addedVoxels << " voxels added of " << t->testedVoxels << " tested, threshold "
                 << t->threshold << ", smoothed noise sigma " << t->noiseSigma);
  CHECK(after >= 0.95);
  // The noise of the smoothed field: 3 % white noise through the binomial kernel keeps
  // (3/8)^(3/2) = 23 % of it, 0.0069, within 25 %.
  CHECK(std::abs(t->noiseSigma - 0.03 * 0.2296) < 0.25 * 0.03 * 0.2296);
  // Every added voxel lies on the branch's ridge, within two voxels of its axis (measured: 34
  // voxels, the farthest 1.5 voxels off, 1 mm from the blurred free end; the selection's
  // voxels stay as they are): none in the background or on the trunk's partial-volume edge.
  const Dims3& d = t->labels.dims();
  int64_t added = 0, astray = 0, notBinary = 0;
  double worst = 0.0;
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i) {
        const int64_t v = t->labels.index(i, j, k);
        notBinary += t->labels.storedAt(v) != 0.0 && t->labels.storedAt(v) != 1.0;
        if (t->labels.storedAt(v) == 0.0 || selected.storedAt(v) != 0.0) continue;
        ++added;
        const Vec3 p = Vec3(double(i), double(j), double(k)) * kSpacing;
        const double off = distanceToPolyline(c.branch, p);
        worst = std::max(worst, off);
        astray += off > 2.0 * kSpacing;
      }
  INFO(added << " added voxels, " << astray << " more than a voxel from the branch's axis (farthest " << worst << " mm)");
  CHECK(notBinary == 0);
  CHECK(added == t->addedVoxels);
  CHECK(astray == 0);
}

TEST_CASE("thin vessels are the same set for 1, 2 and 3 threads", "[analysis][thin][determinism]") {
  const ThinCase& c = thinCase();
  std::vector<uint8_t> reference;
  for (int threads : {1, 2, 3}) {
    analysis::ThinVesselOptions o;
    o.threads = threads;
    auto t = analysis::addThinVessels(c.selection.wallField, c.selection.hysteresis.labels, o);
    REQUIRE(t.ok());
    if (reference.empty()) reference = t->labels.bytes();
    INFO("threads " << threads);
    CHECK(t->labels.bytes() == reference);
  }
}

TEST_CASE("bad inputs to the thin-vessel step give clear errors", "[analysis][thin][errors]") {
  const ThinCase& c = thinCase();
  const Volume& field = c.selection.wallField;
  const Volume& labels = c.selection.hysteresis.labels;
  SECTION("labels that are not uint8") {
    auto t = analysis::addThinVessels(field, field, {});
    REQUIRE_FALSE(t.ok());
    CHECK(t.error().message.find("uint8") != std::string::npos);
  }
  SECTION("labels on another grid") {
    auto other = Volume::create(Dims3{8, 8, 8}, VoxelType::UInt8, labels.worldFromVoxel());
    REQUIRE(other.ok());
    auto t = analysis::addThinVessels(field, *other, {});
    REQUIRE_FALSE(t.ok());
    CHECK(t.error().message.find("different grids") != std::string::npos);
  }
  SECTION("options out of range") {
    for (int which = 0; which < 4; ++which) {
      analysis::ThinVesselOptions o;
      if (which == 0) o.noiseSigmas = 0.0;
      if (which == 1) o.minContrast = 1.0;
      if (which == 2) o.tubeRatio = 0.0;
      if (which == 3) o.axisRatio = -1.0;
      auto t = analysis::addThinVessels(field, labels, o);
      INFO("option " << which);
      REQUIRE_FALSE(t.ok());
      CHECK(t.error().message.find("thin vessels") != std::string::npos);
    }
  }
}

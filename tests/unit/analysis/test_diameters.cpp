// Diameters in the normal plane against tubes of known radius (0.4-4 mm), straight and curved,
// blurred by a Gaussian point spread of 0.5 and 1 voxel, with noise. Tolerance (issue 14):
// mean diameter within 5 % and within 0.1 mm for diameters of 2 voxels and more.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/vessel_analysis.h"
#include "unit/analysis/analysis_test_util.h"

using namespace af;
using namespace af::test;

namespace {
constexpr double kSpacing = 0.5;
}  // namespace

TEST_CASE("mean diameters of blurred noisy tubes of 0.4-4 mm are within 5 % and 0.1 mm from 2 voxels up",
          "[analysis][diameters]") {
  for (const TreeCase& c : treeCases()) {
    const TreePhantom& t = c.tree;
    INFO(c.error);
    REQUIRE(c.error.empty());
    const analysis::VesselAnalysis* a = &c.analysis;
    INFO("curved " << c.curved << " psf " << c.psfVoxels << " voxels; estimated sigma " << a->measures.psfSigmaMm
                   << " mm from " << a->measures.psfSamples << " points");
    // The trunk, away from its ends and from the branch openings.
    const auto trunkPts = pointsNear(*a, t.trunk, 2.0, [&](const Vec3& p) { return diameterSamplePoint(t, -1, p); });
    REQUIRE(trunkPts.size() > 10);
    const double trunk = meanDiameter(*a, trunkPts);
    INFO("trunk: " << trunk << " mm (true 8)");
    CHECK(std::abs(trunk - 2.0 * t.trunkRadiusMm) <= 0.05 * 2.0 * t.trunkRadiusMm);
    CHECK(std::abs(trunk - 2.0 * t.trunkRadiusMm) <= 0.1);
    for (size_t b = 0; b < t.branches.size(); ++b) {
      const double r = t.branchRadiiMm[b];
      const auto pts = pointsNear(*a, t.branches[b], std::max(1.0, r), [&](const Vec3& p) { return diameterSamplePoint(t, int(b), p); });
      const double d = meanDiameter(*a, pts);
      INFO("branch radius " << r << ": " << pts.size() << " points, mean diameter " << d << " mm (true " << 2 * r << ")");
      if (2.0 * r < 2.0 * kSpacing) {
        // Below 2 voxels: reported, not held to the tolerance.
        WARN("radius " << r << " mm: diameter " << d << " (true " << 2 * r << ", below 2 voxels)");
        continue;
      }
      REQUIRE(pts.size() > 5);
      CHECK(std::abs(d - 2.0 * r) <= 0.05 * 2.0 * r);
      CHECK(std::abs(d - 2.0 * r) <= 0.1);
    }
  }
}

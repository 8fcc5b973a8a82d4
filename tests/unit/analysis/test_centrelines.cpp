// Centreline graphs against ground truth: the seeded 3DRA phantom of engine/sim (its vessel
// tree's centrelines), a straight tube, and the same graph for any thread count.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/centreline_json.h"
#include "analysis/report_json.h"
#include "analysis/vessel_analysis.h"
#include "sim/phantom.h"
#include "unit/analysis/analysis_test_util.h"

using namespace af;
using namespace af::test;

namespace {

const sim::Phantom& angioPhantom() {
  static const sim::Phantom ph = [] {
    sim::PhantomOptions o;
    o.size = 256;
    auto r = sim::generatePhantom(o);
    REQUIRE(r.ok());
    return std::move(r).value();
  }();
  return ph;
}

// Everything of the report but its timings, for comparing runs.
std::string resultText(const analysis::VesselAnalysis& a) {
  nlohmann::json r = analysis::reportJson(a);
  r.erase("timings_ms");
  return r.dump() + analysis::centrelinesJson(a.graph).dump();
}

}  // namespace

TEST_CASE("on the 3DRA phantom the centrelines lie within half a voxel of the true ones and find every branch",
          "[analysis][centrelines][phantom]") {
  const sim::Phantom& ph = angioPhantom();
  auto a = analysis::analyzeVessels(ph.volume, {});
  REQUIRE(a.ok());
  const double voxel = ph.volume.spacingMm().x;
  const sim::VesselTree& tree = ph.anatomy.vessels;
  // The sac and the nidus tangle have no single true centreline: points inside them are left out.
  auto inBlob = [&](const Vec3& p) {
    return glm::length(p - tree.aneurysm.centerMm) < tree.aneurysm.radiusMm + voxel ||
           glm::length(p - tree.nidus.centerMm) < tree.nidus.radiusMm + voxel;
  };
  double sum = 0.0;
  int64_t count = 0;
  for (const analysis::CentrelineSegment& s : a->graph.segments)
    for (const Vec3& p : s.pointsMm) {
      if (inBlob(p)) continue;
      double best = 1e30;
      for (const sim::VesselSegment& g : tree.segments) best = std::min(best, distanceToPolyline(g.pointsMm, p));
      sum += best;
      ++count;
    }
  const double mean = sum / double(count);
  INFO(a->graph.segments.size() << " segments, " << a->graph.nodes.size() << " nodes, " << count
                                << " points; mean distance to the true centrelines " << mean << " mm (voxel " << voxel << ")");
  CHECK(count > 500);
  CHECK(mean < 0.5 * voxel);

  // Every true branch of 2 voxels' diameter or more outside the blobs is found: 80 % of its
  // points (past its parent's lumen) have a measured centreline point within max(its radius, a
  // voxel). Thinner branches (the phantom's 0.5-0.8 mm radii at 0.8 mm voxels) are counted and
  // reported; most are found.
  int branches = 0, thin = 0, thinFound = 0;
  for (size_t i = 0; i < tree.segments.size(); ++i) {
    const sim::VesselSegment& g = tree.segments[i];
    if (g.kind == sim::VesselKind::Nidus) continue;
    const double parentRadius = g.parent >= 0 ? tree.segments[size_t(g.parent)].radiiMm[size_t(g.parentPointIndex)] : 0.0;
    int considered = 0, covered = 0;
    for (size_t p = 0; p < g.pointsMm.size(); ++p) {
      const Vec3 q = g.pointsMm[p];
      if (inBlob(q) || glm::length(q - g.pointsMm.front()) < parentRadius + 2.0 * voxel) continue;
      ++considered;
      const double reach = std::max(g.radiiMm[p], voxel);
      bool hit = false;
      for (const analysis::CentrelineSegment& s : a->graph.segments) {
        for (const Vec3& m : s.pointsMm)
          if (glm::length(m - q) <= reach) {
            hit = true;
            break;
          }
        if (hit) break;
      }
      covered += hit;
    }
    if (considered < 3) continue;
    double meanRadius = 0.0;
    for (double r : g.radiiMm) meanRadius += r / double(g.radiiMm.size());
    const bool found = double(covered) >= 0.8 * double(considered);
    if (meanRadius < voxel) {
      ++thin;
      thinFound += found;
      continue;
    }
    ++branches;
    INFO("true segment " << i << " (generation " << g.generation << ", mean radius " << meanRadius << " mm): " << covered
                         << " of " << considered << " points covered");
    CHECK(found);
  }
  WARN("branches of 2 voxels and more: " << branches << " (all must be found); thinner: " << thinFound << " of " << thin
                                         << " found");
  CHECK(branches > 20);
  CHECK(thinFound >= 0.75 * thin);
}

TEST_CASE("a straight tube gives one segment between two ends on its axis", "[analysis][centrelines]") {
  TubePhantomSpec s;
  s.dims = Dims3{60, 30, 30};
  s.spacingMm = 0.5;
  s.psfSigmaVoxels = 0.7;
  s.noiseSigma = 20.0;
  const std::vector<Vec3> axis = arcPolyline(Vec3(3.0, 7.3, 7.1), Vec3(1, 0.2, 0.1), Vec3(0, 1, 0), 22.0, 0.0, 0.25);
  s.tubes.push_back({axis, std::vector<double>(axis.size(), 2.0)});
  auto a = analysis::analyzeVessels(makeTubePhantom(s), {});
  REQUIRE(a.ok());
  REQUIRE(a->graph.segments.size() == 1);
  REQUIRE(a->graph.nodes.size() == 2);
  CHECK(a->graph.nodes[0].kind == analysis::NodeKind::End);
  CHECK(a->graph.nodes[1].kind == analysis::NodeKind::End);
  // The tube's ends are hemispheres: the centreline runs on into them, along the axis's line.
  const Vec3 dir = glm::normalize(axis.back() - axis.front());
  const std::vector<Vec3> line{axis.front() - 3.0 * dir, axis.back() + 3.0 * dir};
  // Along the cylinder within a quarter voxel; in the hemispherical ends, whose normal planes
  // cut the cap obliquely, within a voxel.
  double worst = 0.0, ends = 0.0;
  const double length = glm::length(axis.back() - axis.front());
  for (const Vec3& p : a->graph.segments[0].pointsMm) {
    const double t = glm::dot(p - axis.front(), dir), d = distanceToPolyline(line, p);
    (t > 0.0 && t < length ? worst : ends) = std::max(t > 0.0 && t < length ? worst : ends, d);
  }
  INFO("largest distance from the axis: along the cylinder " << worst << " mm, in the end caps " << ends << " mm");
  CHECK(worst < 0.25 * s.spacingMm);
  CHECK(ends < s.spacingMm);
}

TEST_CASE("the analysis is identical for 1, 2 and 3 threads", "[analysis][determinism]") {
  const sim::Phantom& ph = angioPhantom();
  std::string reference;
  for (int threads : {1, 2, 3}) {
    analysis::VesselAnalysisOptions o;
    o.threads = threads;
    auto a = analysis::analyzeVessels(ph.volume, o);
    REQUIRE(a.ok());
    const std::string text = resultText(*a);
    if (reference.empty()) reference = text;
    INFO("threads " << threads);
    CHECK(text == reference);
    CHECK(a->segmentation.mesh.triangleCount() > 0);
  }
}

TEST_CASE("bad inputs to the analysis give clear errors", "[analysis][errors]") {
  SECTION("explicit thresholds") {
    analysis::VesselAnalysisOptions o;
    o.segmentation.lower = 500.0;
    o.segmentation.upper = 800.0;
    TubePhantomSpec s;
    s.dims = Dims3{16, 16, 16};
    auto a = analysis::analyzeVessels(makeTubePhantom(s), o);
    REQUIRE_FALSE(a.ok());
    CHECK(a.error().message.find("automatic") != std::string::npos);
  }
  SECTION("a volume without vessels") {
    TubePhantomSpec s;
    s.dims = Dims3{32, 32, 32};
    s.noiseSigma = 10.0;
    auto a = analysis::analyzeVessels(makeTubePhantom(s), {});
    REQUIRE_FALSE(a.ok());
    CHECK(a.error().message.find("no vessels") != std::string::npos);
  }
  SECTION("a label map that is not uint8") {
    TubePhantomSpec s;
    s.dims = Dims3{8, 8, 8};
    auto g = analysis::extractCentrelines(makeTubePhantom(s));
    REQUIRE_FALSE(g.ok());
    CHECK(g.error().message.find("uint8") != std::string::npos);
  }
}

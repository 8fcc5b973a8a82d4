// Centreline graphs against ground truth: the seeded 3DRA phantom of engine/sim (its vessel
// tree's centrelines: distance, every branch found, none invented), the tree phantoms of the
// diameter tests (every branch found, the thinnest at a point spread of 1 voxel included), a
// straight tube, and the same graph for any thread count; and the phantom's aneurysm measured at
// a seed against its closed form.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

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

// The phantom's analysis with the default options, once per test binary.
const analysis::VesselAnalysis& angioAnalysis() {
  static const analysis::VesselAnalysis a = [] {
    auto r = analysis::analyzeVessels(angioPhantom().volume, {});
    REQUIRE(r.ok());
    return std::move(r).value();
  }();
  return a;
}

// Everything of the report but its timings, for comparing runs.
std::string resultText(const analysis::VesselAnalysis& a) {
  nlohmann::json r = analysis::reportJson(a);
  r.erase("timings_ms");
  return r.dump() + analysis::centrelinesJson(a.graph).dump();
}

// The sac and the nidus tangle have no single true centreline: points inside them are left out.
bool inBlob(const sim::VesselTree& tree, double voxel, const Vec3& p) {
  return glm::length(p - tree.aneurysm.centerMm) < tree.aneurysm.radiusMm + voxel ||
         glm::length(p - tree.nidus.centerMm) < tree.nidus.radiusMm + voxel;
}

// Whether a measured centreline (a polyline: its points are about a voxel apart) passes within
// reach of p.
bool covered(const analysis::CentrelineGraph& graph, const Vec3& p, double reach) {
  for (const analysis::CentrelineSegment& s : graph.segments)
    if (distanceToPolyline(s.pointsMm, p) <= reach) return true;
  return false;
}

std::string text(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return s.str();
}

struct BranchCount {
  int thick = 0, thickFound = 0, thin = 0, thinFound = 0;  // thin: mean radius under a voxel
  std::string missed;                                      // one line per branch not found
};

// A true branch is found when 80 % of its points outside the blobs and past its parent's lumen
// (+ 2 voxels) lie within max(its radius, a voxel) of a measured centreline.
BranchCount countFoundBranches(const analysis::VesselAnalysis& a, const sim::VesselTree& tree, double voxel) {
  BranchCount n;
  for (size_t i = 0; i < tree.segments.size(); ++i) {
    const sim::VesselSegment& g = tree.segments[i];
    if (g.kind == sim::VesselKind::Nidus) continue;
    const double parentRadius = g.parent >= 0 ? tree.segments[size_t(g.parent)].radiiMm[size_t(g.parentPointIndex)] : 0.0;
    int considered = 0, hits = 0;
    for (size_t p = 0; p < g.pointsMm.size(); ++p) {
      const Vec3 q = g.pointsMm[p];
      if (inBlob(tree, voxel, q) || glm::length(q - g.pointsMm.front()) < parentRadius + 2.0 * voxel) continue;
      ++considered;
      hits += covered(a.graph, q, std::max(g.radiiMm[p], voxel));
    }
    if (considered < 3) continue;
    double meanRadius = 0.0;
    for (double r : g.radiiMm) meanRadius += r / double(g.radiiMm.size());
    const bool found = double(hits) >= 0.8 * double(considered);
    if (!found)
      n.missed += "true segment " + std::to_string(i) + " (generation " + std::to_string(g.generation) + ", mean radius " +
                  std::to_string(meanRadius) + " mm, from " + text(g.pointsMm.front()) + " to " + text(g.pointsMm.back()) +
                  "): " + std::to_string(hits) + " of " + std::to_string(considered) + " points covered\n";
    (meanRadius < voxel ? n.thin : n.thick) += 1;
    (meanRadius < voxel ? n.thinFound : n.thickFound) += found;
  }
  return n;
}

struct FalseBranches {
  int segments = 0;     // measured segments with a point more than 2 voxels outside every true lumen
  double worstMm = 0.0; // the farthest such distance (outside the blobs)
};

FalseBranches falseBranches(const analysis::VesselAnalysis& a, const sim::VesselTree& tree, double voxel) {
  FalseBranches f;
  for (const analysis::CentrelineSegment& s : a.graph.segments) {
    bool astray = false;
    for (const Vec3& p : s.pointsMm) {
      if (inBlob(tree, voxel, p)) continue;
      double outside = 1e30;
      for (const sim::VesselSegment& g : tree.segments)
        for (size_t q = 0; q < g.pointsMm.size(); ++q) outside = std::min(outside, glm::length(p - g.pointsMm[q]) - g.radiiMm[q]);
      f.worstMm = std::max(f.worstMm, outside);
      astray = astray || outside > 2.0 * voxel;
    }
    f.segments += astray;
  }
  return f;
}

// Share of tree branch b's axis points inside the grid and past the trunk's lumen (+ 2 voxels)
// within max(its radius, a voxel) of a measured centreline (the curved branches run out of
// the grid).
double treeBranchCoverage(const TreePhantom& t, size_t b, const analysis::CentrelineGraph& graph) {
  const double h = t.spec.spacingMm, r = t.branchRadiiMm[b];
  const Vec3 extent = Vec3(double(t.spec.dims.x - 1), double(t.spec.dims.y - 1), double(t.spec.dims.z - 1)) * h;
  int considered = 0, hits = 0;
  for (const Vec3& q : t.branches[b]) {
    if (glm::any(glm::greaterThan(q, extent)) || glm::any(glm::lessThan(q, Vec3(0.0)))) continue;
    if (std::abs(q.y - t.trunkY) < t.trunkRadiusMm + 2.0 * h) continue;
    ++considered;
    hits += covered(graph, q, std::max(r, h));
  }
  REQUIRE(considered > 40);
  return double(hits) / double(considered);
}

}  // namespace

TEST_CASE("on the 3DRA phantom the centrelines lie within half a voxel of the true ones, find every branch and invent none",
          "[analysis][centrelines][phantom]") {
  const sim::Phantom& ph = angioPhantom();
  const analysis::VesselAnalysis& a = angioAnalysis();
  const double voxel = ph.volume.spacingMm().x;
  const sim::VesselTree& tree = ph.anatomy.vessels;
  double sum = 0.0;
  int64_t count = 0;
  for (const analysis::CentrelineSegment& s : a.graph.segments)
    for (const Vec3& p : s.pointsMm) {
      if (inBlob(tree, voxel, p)) continue;
      double best = 1e30;
      for (const sim::VesselSegment& g : tree.segments) best = std::min(best, distanceToPolyline(g.pointsMm, p));
      sum += best;
      ++count;
    }
  const double mean = sum / double(count);
  INFO(a.graph.segments.size() << " segments, " << a.graph.nodes.size() << " nodes, " << count
                                << " points; mean distance to the true centrelines " << mean << " mm (voxel " << voxel << ")");
  CHECK(count > 500);
  CHECK(mean < 0.5 * voxel);

  // Every true branch outside the blobs is found: 80 % of its points (past its parent's lumen)
  // lie within max(its radius, a voxel) of a measured centreline. That includes the thinner
  // ones (the phantom's 0.5-0.8 mm radii at 0.8 mm voxels), which break into pieces under the
  // phantom's bone-guard selection (58 % of the contrast) and are followed along their ridges
  // (analysis/thin_vessels.h): 123 of 140 were found before that step, 138 with it, all 140
  // with the rescue of hidden branches (centreline.h, step 5). The two it rescues: one runs
  // within 1-1.5 voxels (wall to wall) of two other thin vessels, the other closes a loop with
  // a vessel it touches; TEASAR's balls (2 dt + 1 voxel) gave their voxels to the neighbour's
  // path.
  const BranchCount found = countFoundBranches(a, tree, voxel);
  WARN("mean distance " << mean << " mm; branches of 2 voxels and more: " << found.thick << ", all found: "
                        << (found.thickFound == found.thick) << "; thinner: " << found.thinFound << " of " << found.thin
                        << " found; " << a.graph.segments.size() << " segments");
  INFO(found.missed);
  CHECK(found.thick > 20);
  CHECK(found.thickFound == found.thick);
  CHECK(found.thin > 100);
  CHECK(found.thinFound == found.thin);

  // No false branch: every measured point outside the blobs lies within 2 voxels of a true
  // lumen (a branch invented in the noise or the background would lie farther).
  const FalseBranches f = falseBranches(a, tree, voxel);
  INFO(f.segments << " segments with points more than 2 voxels outside every true vessel; the farthest point "
                  << f.worstMm << " mm outside");
  CHECK(f.segments == 0);
}

TEST_CASE("on the 3DRA phantom, which has no stenosis, the lesions found on its thin branches are flagged below the "
          "resolution",
          "[analysis][stenosis][phantom]") {
  // engine/sim models no stenosis: every lesion reported is a false one. Outside the nidus and
  // the sac (whose tangles and domes have no single calibre) nearly all lie on the branches of
  // 1.2-1.7 voxels, under the 2 voxels from which diameters are measured within 5 %
  // (stenosis.h): those must carry the flag (the report's "below_resolution"), so that at most
  // a tenth of them are left as measured stenoses.
  const sim::Phantom& ph = angioPhantom();
  const analysis::VesselAnalysis& a = angioAnalysis();
  const double voxel = ph.volume.spacingMm().x;
  int reported = 0, flagged = 0;
  for (const analysis::Stenosis& st : a.stenoses) {
    if (inBlob(ph.anatomy.vessels, voxel, st.locationMm)) continue;
    ++reported;
    flagged += st.belowResolution;
    if (!st.belowResolution)
      UNSCOPED_INFO("not flagged: segment " << st.segment << " at " << text(st.locationMm) << ", " << st.degreePercent
                                            << " %, reference " << st.referenceDiameterMm << " mm");
    const double resolution = std::max(2.0 * voxel, 2.3548 * a.measures.psfSigmaMm);
    CHECK(std::abs(st.resolutionMm - resolution) < 1e-3);
    CHECK(st.belowResolution == (st.referenceDiameterMm < st.resolutionMm));
  }
  WARN(reported << " stenoses outside the blobs (all false), " << flagged << " flagged below the resolution (point spread "
                << a.measures.psfSigmaMm << " mm)");
  CHECK(reported > 10);
  CHECK(10 * (reported - flagged) <= reported);
  const nlohmann::json report = analysis::reportJson(a);
  REQUIRE(report["stenoses"].size() == a.stenoses.size());
  for (size_t i = 0; i < a.stenoses.size(); ++i) CHECK(report["stenoses"][i]["below_resolution"] == a.stenoses[i].belowResolution);
}

TEST_CASE("on the 3DRA phantom TEASAR alone misses thin branches hidden beside others, which the rescue finds",
          "[analysis][centrelines][phantom]") {
  // The count above could pass for another reason than step 5 of centreline.h: without the
  // rescue, the branches hidden in a neighbour's balls are missed (2 on the seeded phantom).
  const sim::Phantom& ph = angioPhantom();
  analysis::VesselAnalysisOptions o;
  o.centrelines.rescueHidden = false;
  auto a = analysis::analyzeVessels(ph.volume, o);
  REQUIRE(a.ok());
  const BranchCount found = countFoundBranches(*a, ph.anatomy.vessels, ph.volume.spacingMm().x);
  INFO(found.missed);
  CHECK(found.thickFound == found.thick);
  CHECK(found.thinFound < found.thin);
}

TEST_CASE("the false-branch check sees the branches a ridge detector without its significance test invents",
          "[analysis][centrelines][phantom]") {
  // The check above could pass vacuously if nothing ever strayed: with the significance of the
  // thin-vessel step at 1 noise sigma and no contrast floor, the ridges of the noise join the
  // tree and show as segments outside every vessel.
  const sim::Phantom& ph = angioPhantom();
  analysis::VesselAnalysisOptions o;
  o.thin.noiseSigmas = 1.0;
  o.thin.minContrast = 0.0;
  auto a = analysis::analyzeVessels(ph.volume, o);
  REQUIRE(a.ok());
  const FalseBranches f = falseBranches(*a, ph.anatomy.vessels, ph.volume.spacingMm().x);
  INFO(f.segments << " false segments, the farthest point " << f.worstMm << " mm outside");
  CHECK(f.segments > 0);
}

TEST_CASE("on the tree phantoms every branch has a centreline, the 0.8 mm one at a point spread of 1 voxel included, "
          "none lies outside the tubes and no junction is taken for an aneurysm",
          "[analysis][centrelines]") {
  for (const TreeCase& c : treeCases()) {
    const TreePhantom& t = c.tree;
    INFO(c.error);
    REQUIRE(c.error.empty());
    const analysis::CentrelineGraph& graph = c.analysis.graph;
    const double h = t.spec.spacingMm;
    INFO("curved " << c.curved << ", point spread " << c.psfVoxels << " voxel: " << graph.segments.size() << " segments");
    for (size_t b = 0; b < t.branches.size(); ++b) {
      const double coverage = treeBranchCoverage(t, b, graph);
      INFO("branch of radius " << t.branchRadiiMm[b] << " mm: " << coverage << " of its points covered");
      CHECK(coverage >= 0.8);
    }
    // The smallest branch peaks at 27 % of the contrast at PSF 1, under the 30 % selection:
    // without the thin-vessel step it has no centreline, so this case tests that step.
    if (c.psfVoxels == 1.0) {
      analysis::VesselAnalysisOptions o;
      o.thinVessels = false;
      auto without = analysis::analyzeVessels(c.volume, o);
      REQUIRE(without.ok());
      CHECK(treeBranchCoverage(t, t.branches.size() - 1, without->graph) < 0.2);
    }
    int astray = 0;
    for (const analysis::CentrelineSegment& s : graph.segments) {
      bool out = false;
      for (const Vec3& p : s.pointsMm) {
        double outside = distanceToPolyline(t.trunk, p) - t.trunkRadiusMm;
        for (size_t b = 0; b < t.branches.size(); ++b)
          outside = std::min(outside, distanceToPolyline(t.branches[b], p) - t.branchRadiiMm[b]);
        out = out || outside > 2.0 * h;
      }
      astray += out;
    }
    CHECK(astray == 0);
    // No sac: the branch points, where the lumen widens, are not aneurysms (AneurysmOptions).
    CHECK(c.analysis.aneurysms.empty());
  }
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

TEST_CASE("the 3DRA phantom's saccular aneurysm, measured at a seed, has the closed form's dome and neck",
          "[analysis][aneurysm][phantom]") {
  // engine/sim puts a sphere of radius R with its centre r + 0.6 R off the trunk's axis (r the
  // trunk's radius there). With the neck on the trunk's wall, 0.6 R from the centre: dome height
  // 1.6 R, dome width 2 R (the equator lies beyond the neck), neck width 2 sqrt(R^2 - (0.6 R)^2)
  // = 1.6 R, volume the cap beyond the neck, pi h^2 (3 R - h) / 3 with h = 1.6 R. The wall is
  // curved (the siphon), so the neck is only nearly planar: within a voxel, as the issue asks.
  const sim::Phantom& ph = angioPhantom();
  const sim::Aneurysm& an = ph.anatomy.vessels.aneurysm;
  analysis::VesselAnalysisOptions o;
  o.aneurysmSeedMm = an.centerMm;
  auto a = analysis::analyzeVessels(ph.volume, o);
  INFO((a.ok() ? std::string() : a.error().message));
  REQUIRE(a.ok());
  REQUIRE(a->aneurysms.size() == 1);
  const analysis::AneurysmMeasures& m = a->aneurysms[0];
  const double R = an.radiusMm, voxel = ph.volume.spacingMm().x, h = 1.6 * R;
  const double capMm3 = kPi * h * h * (3.0 * R - h) / 3.0;
  INFO("R " << R << ": dome height " << m.domeHeightMm << " (" << 1.6 * R << "), width " << m.domeWidthMm << " (" << 2.0 * R
            << "), neck " << m.neckWidthMm << " (" << 1.6 * R << "), volume " << m.volumeMm3 << " (" << capMm3 << ")");
  CHECK(std::abs(m.domeHeightMm - 1.6 * R) <= voxel);
  CHECK(std::abs(m.domeWidthMm - 2.0 * R) <= voxel);
  CHECK(std::abs(m.neckWidthMm - 1.6 * R) <= voxel);
  CHECK(std::abs(m.volumeMm3 - capMm3) <= 0.05 * capMm3);
  CHECK(m.aspectRatio == Approx(m.domeHeightMm / m.neckWidthMm));
}

TEST_CASE("the tree search finds the 3DRA phantom's sidewall aneurysm, and only it", "[analysis][aneurysm][phantom]") {
  // The sac (R 4.07 mm on the trunk's 2.7 mm siphon) sits on a short terminal spur whose largest
  // lumen radius is 4.02 mm against its parent's 2.66 and 2.82 (ratio 1.43): found with the
  // default minRadiusRatio 1.4, measured as the seed measures it. At 1.3 a second, false sac
  // 106 mm away appears (a margin measured on this one phantom only).
  const sim::Phantom& ph = angioPhantom();
  const sim::Aneurysm& an = ph.anatomy.vessels.aneurysm;
  const analysis::VesselAnalysis& a = angioAnalysis();
  REQUIRE(a.aneurysms.size() == 1);
  const analysis::AneurysmMeasures& m = a.aneurysms[0];
  const double R = an.radiusMm, voxel = ph.volume.spacingMm().x;
  INFO("neck centre " << glm::length(m.neckCentreMm - an.centerMm) << " mm from the sphere's centre; dome height "
                      << m.domeHeightMm << ", width " << m.domeWidthMm << ", neck " << m.neckWidthMm);
  CHECK(glm::length(m.neckCentreMm - an.centerMm) < R);
  CHECK(std::abs(m.domeHeightMm - 1.6 * R) <= voxel);
  CHECK(std::abs(m.domeWidthMm - 2.0 * R) <= voxel);
  CHECK(std::abs(m.neckWidthMm - 1.6 * R) <= voxel);
}

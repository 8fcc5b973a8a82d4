// Helpers for the analysis tests: which measured centreline points belong to a true tube, the
// mean of a measure over them, and the tree phantoms with their analyses.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/vessel_analysis.h"
#include "unit/analysis/tube_phantom.h"

namespace af::test {

struct PointRef {
  size_t segment, index;
};

// Measured points within `reach` mm of the true axis and accepted by `keep` (a predicate on
// the true axis point nearest to them, e.g. away from junctions and free ends).
inline std::vector<PointRef> pointsNear(const analysis::VesselAnalysis& a, const std::vector<Vec3>& axis, double reach,
                                        const std::function<bool(const Vec3&)>& keep) {
  std::vector<PointRef> out;
  for (size_t s = 0; s < a.graph.segments.size(); ++s)
    for (size_t i = 0; i < a.graph.segments[s].pointsMm.size(); ++i) {
      const Vec3 p = a.graph.segments[s].pointsMm[i];
      if (distanceToPolyline(axis, p) > reach) continue;
      if (keep && !keep(p)) continue;
      out.push_back({s, i});
    }
  return out;
}

inline double meanDiameter(const analysis::VesselAnalysis& a, const std::vector<PointRef>& pts) {
  double sum = 0.0;
  for (const PointRef& r : pts) sum += a.measures.segments[r.segment][r.index].meanDiameterMm;
  return pts.empty() ? 0.0 : sum / double(pts.size());
}

// The four tree phantoms of the tests (straight and curved, point spread 0.5 and 1 voxel,
// seed 11), each analysed with the default options once per test binary; error is the
// analysis's message when it failed.
struct TreeCase {
  bool curved = false;
  double psfVoxels = 0.0;
  TreePhantom tree;
  Volume volume;
  analysis::VesselAnalysis analysis;
  std::string error;
};

inline const std::vector<TreeCase>& treeCases() {
  static const std::vector<TreeCase> cases = [] {
    std::vector<TreeCase> out;
    for (bool curved : {false, true})
      for (double psf : {0.5, 1.0}) {
        TreeCase c;
        c.curved = curved;
        c.psfVoxels = psf;
        c.tree = diameterTreePhantom(curved, psf, 11);
        c.volume = makeTubePhantom(c.tree.spec);
        auto a = analysis::analyzeVessels(c.volume, {});
        if (a.ok()) c.analysis = std::move(a).value();
        else c.error = a.error().message;
        out.push_back(std::move(c));
      }
    return out;
  }();
  return cases;
}

}  // namespace af::test

// Stenoses along a centreline segment, NASCET-style: degree = 100 (1 - d_min / d_ref) in % of
// diameter, d_min the narrowest (minimum) lumen diameter at the throat and d_ref the healthy
// diameter on either side of it.
//
// Along the segment, the corrected mean diameter (cross_section.h) is smoothed over about one
// healthy radius. The healthy diameter is the median of the segment's mean diameters; points
// below (1 - minDegree) of it, grouped into runs, are candidate lesions. For each: the proximal
// reference is the median mean diameter over referenceLengthFactor x d_healthy before the run
// (beyond a gap of half a healthy diameter), the distal one the same after it; d_ref is their
// mean, or the one that exists at a segment end. The throat is the point of smallest minimum
// diameter in the run; a lesion below minDegreePercent is dropped. Length: the arc length over
// which the mean diameter is below d_ref by more than half the throat's narrowing (full width
// at half depth). Points near the segment's ends (one healthy diameter) are not throats: the
// normal plane of a bifurcation is not a lumen cross-section.
#pragma once

#include <vector>

#include "analysis/centreline_graph.h"
#include "analysis/cross_section.h"

namespace af::analysis {

struct StenosisOptions {
  double minDegreePercent = 20.0;
  double referenceLengthFactor = 2.0;
};

struct Stenosis {
  int segment = 0;
  int throatIndex = 0;           // point index in the segment
  double degreePercent = 0.0;
  double lengthMm = 0.0;
  Vec3 locationMm{0.0};
  double minDiameterMm = 0.0, referenceDiameterMm = 0.0;
};

std::vector<Stenosis> findStenoses(const CentrelineGraph& graph, const VesselMeasures& measures,
                                   const StenosisOptions& options = {});

}  // namespace af::analysis

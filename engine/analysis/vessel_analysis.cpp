#include "analysis/vessel_analysis.h"

#include <chrono>

#include "core/mesh_topology.h"
#include "core/timing.h"

namespace af::analysis {

Result<VesselAnalysis> analyzeVessels(const Volume& volume, const VesselAnalysisOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  if (o.segmentation.lower || o.segmentation.upper)
    return makeError(ErrorCode::InvalidArgument, "vessel analysis: the thresholds must be automatic (the wall is half-way "
                                                 "to the lumen mode the histogram gives)");
  VesselAnalysis a;
  seg::VesselSegmentationOptions so = o.segmentation;
  so.halfMaximumWall = true;
  so.thresholds.selectionFraction = o.selectionFraction;
  so.threads = o.threads;
  AF_ASSIGN(a.segmentation, seg::segmentVessels(volume, so));
  if (!a.segmentation.wallAtHalfMaximum)
    return makeError(ErrorCode::InvalidArgument, "vessel analysis: no half-maximum wall (no automatic lumen mode)");
  a.volumeMm3 = a.segmentation.mesh.triangleCount() > 0 ? enclosedVolumeMm3(a.segmentation.mesh) : 0.0;
  a.segmentationMs = a.segmentation.totalMs;

  auto t = Clock::now();
  if (o.thinVessels) {
    ThinVesselOptions to = o.thin;
    to.threads = o.threads;
    AF_ASSIGN(a.thin, addThinVessels(a.segmentation.wallField, a.segmentation.hysteresis.labels, to));
  }
  a.thinVesselMs = millisecondsSince(t);

  t = Clock::now();
  CentrelineOptions co = o.centrelines;
  co.threads = o.threads;
  AF_ASSIGN(a.graph, extractCentrelines(o.thinVessels ? a.thin.labels : a.segmentation.hysteresis.labels, co));
  // Nothing after the centrelines reads the thin-vessel labels (a copy of the grid: 16.6 MB on
  // avm_angio); the wall, the mesh and the sacs stay on the selection's.
  a.thin.labels = Volume();
  a.centrelineMs = millisecondsSince(t);

  t = Clock::now();
  CrossSectionOptions xo = o.crossSections;
  xo.threads = o.threads;
  AF_ASSIGN(a.measures, measureCrossSections(a.segmentation.wallField, a.graph, xo));
  a.crossSectionMs = millisecondsSince(t);

  t = Clock::now();
  a.stenoses = findStenoses(a.graph, a.measures, volume.worldFromVoxel(), o.stenoses);
  a.stenosisMs = millisecondsSince(t);

  t = Clock::now();
  AneurysmOptions ao = o.aneurysms;
  ao.threads = o.threads;
  if (o.aneurysmSeedMm) {
    AF_ASSIGN(const AneurysmMeasures m, measureAneurysmAt(a.graph, a.segmentation.hysteresis.labels,
                                                          a.segmentation.wallField, *o.aneurysmSeedMm, ao));
    a.aneurysms.push_back(m);
  } else {
    a.aneurysms = findAneurysms(a.graph, a.segmentation.hysteresis.labels, a.segmentation.wallField, ao);
  }
  a.aneurysmMs = millisecondsSince(t);
  a.totalMs = millisecondsSince(start);
  return a;
}

}  // namespace af::analysis

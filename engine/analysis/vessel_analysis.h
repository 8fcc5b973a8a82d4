// Vessel analysis end to end (issue 14): the segmentation with the wall at the half-maximum
// (segmentation/vessel_pipeline.h, automatic thresholds), the centreline graph of its labels
// (centreline.h) with the thin vessels that the selection misses in places (thin_vessels.h),
// diameters in the normal plane with the blur correction (cross_section.h),
// stenoses (stenosis.h) and saccular aneurysms (aneurysm.h), with the time of each step.
#pragma once

#include <optional>
#include <vector>

#include "analysis/aneurysm.h"
#include "analysis/centreline.h"
#include "analysis/cross_section.h"
#include "analysis/stenosis.h"
#include "analysis/thin_vessels.h"
#include "segmentation/vessel_pipeline.h"

namespace af::analysis {

struct VesselAnalysisOptions {
  seg::VesselSegmentationOptions segmentation;  // thresholds stay automatic: the wall needs the lumen mode
  CentrelineOptions centrelines;
  CrossSectionOptions crossSections;
  StenosisOptions stenoses;
  AneurysmOptions aneurysms;
  std::optional<Vec3> aneurysmSeedMm;  // measure the aneurysm there instead of searching the tree
  // Vessel voxels are selected from this fraction of the contrast (thresholds.h), below the
  // wall's half, so that vessels blurred below half contrast still get a centreline and a
  // diameter from their contrast (cross_section.h); the mesh stays at the half-maximum.
  double selectionFraction = 0.3;
  // The centrelines also follow the ridge voxels connected to the selection (thin_vessels.h);
  // false: the selection's labels alone.
  bool thinVessels = true;
  ThinVesselOptions thin;
  int threads = 0;
};

struct VesselAnalysis {
  seg::VesselSegmentation segmentation;
  ThinVessels thin;                   // the step's counts; its labels are released once the centrelines are traced
  CentrelineGraph graph;
  VesselMeasures measures;
  std::vector<Stenosis> stenoses;
  std::vector<AneurysmMeasures> aneurysms;
  double volumeMm3 = 0.0;  // enclosed by the wall mesh
  double segmentationMs = 0.0, thinVesselMs = 0.0, centrelineMs = 0.0, crossSectionMs = 0.0, stenosisMs = 0.0, aneurysmMs = 0.0,
         totalMs = 0.0;
};

// Errors: those of segmentVessels; thresholds given in the options (the wall needs the
// automatic lumen mode); an aneurysm seed that is not in a sac (measureAneurysmAt).
Result<VesselAnalysis> analyzeVessels(const Volume& volume, const VesselAnalysisOptions& options = {});

}  // namespace af::analysis

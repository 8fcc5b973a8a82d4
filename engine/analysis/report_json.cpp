#include "analysis/report_json.h"

#include "io/output_file.h"

namespace af::analysis {

namespace {
nlohmann::json point(const Vec3& p) { return nlohmann::json::array({p.x, p.y, p.z}); }
}  // namespace

nlohmann::json reportJson(const VesselAnalysis& a) {
  nlohmann::json r;
  r["format"] = "angiofuse-vessel-report";
  r["version"] = 1;
  r["volume_mm3"] = a.volumeMm3;
  r["psf_sigma_mm"] = a.measures.psfSigmaMm;
  const seg::VesselSegmentation& s = a.segmentation;
  r["thresholds"] = {{"lower", s.lower}, {"upper", s.upper},
                     {"background", s.automatic ? s.automatic->backgroundValue : 0.0},
                     {"lumen", s.automatic ? s.automatic->vesselValue : 0.0}};
  r["thin_vessels"] = {{"added_voxels", a.thin.addedVoxels}, {"threshold", a.thin.threshold},
                       {"noise_sigma", a.thin.noiseSigma}};
  nlohmann::json segments = nlohmann::json::array();
  for (size_t i = 0; i < a.graph.segments.size(); ++i) {
    const CentrelineSegment& seg = a.graph.segments[i];
    nlohmann::json pts = nlohmann::json::array(), mean = nlohmann::json::array(), mn = nlohmann::json::array(),
                   mx = nlohmann::json::array(), wall = nlohmann::json::array();
    for (size_t p = 0; p < seg.pointsMm.size(); ++p) {
      pts.push_back(point(seg.pointsMm[p]));
      const CrossSection& cs = a.measures.segments[i][p];
      mean.push_back(cs.meanDiameterMm);
      mn.push_back(cs.minDiameterMm);
      mx.push_back(cs.maxDiameterMm);
      wall.push_back(cs.wallFound);
    }
    segments.push_back({{"id", seg.id}, {"from_node", seg.fromNode}, {"to_node", seg.toNode},
                        {"length_mm", segmentLengthMm(seg)}, {"points_mm", pts}, {"diameter_mm", mean},
                        {"min_diameter_mm", mn}, {"max_diameter_mm", mx}, {"wall_found", wall}});
  }
  r["segments"] = segments;
  nlohmann::json stenoses = nlohmann::json::array();
  for (const Stenosis& st : a.stenoses)
    stenoses.push_back({{"segment", st.segment}, {"degree_percent", st.degreePercent}, {"length_mm", st.lengthMm},
                        {"location_mm", point(st.locationMm)}, {"min_diameter_mm", st.minDiameterMm},
                        {"reference_diameter_mm", st.referenceDiameterMm}, {"resolution_mm", st.resolutionMm},
                        {"below_resolution", st.belowResolution}});
  r["stenoses"] = stenoses;
  nlohmann::json aneurysms = nlohmann::json::array();
  for (const AneurysmMeasures& m : a.aneurysms)
    aneurysms.push_back({{"segment", m.segment}, {"dome_height_mm", m.domeHeightMm}, {"dome_width_mm", m.domeWidthMm},
                         {"neck_width_mm", m.neckWidthMm}, {"aspect_ratio", m.aspectRatio}, {"volume_mm3", m.volumeMm3},
                         {"neck_centre_mm", point(m.neckCentreMm)}, {"neck_normal", point(m.neckNormal)}});
  r["aneurysms"] = aneurysms;
  r["timings_ms"] = {{"segmentation", a.segmentationMs}, {"wall_field", s.backgroundMs},
                     {"thin_vessels", a.thinVesselMs}, {"centrelines", a.centrelineMs},
                     {"cross_sections", a.crossSectionMs}, {"stenoses", a.stenosisMs}, {"aneurysms", a.aneurysmMs},
                     {"total", a.totalMs}};
  return r;
}

Status writeReport(const VesselAnalysis& analysis, const std::string& path) {
  return io::writeFileAtomically(path, reportJson(analysis).dump() + "\n");
}

}  // namespace af::analysis

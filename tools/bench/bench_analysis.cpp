// Benchmark of the vessel analysis (issue 14): the whole analysis of avm_angio step by step, the
// segmentation plus mesh alone (issue 5's 300 ms budget), and the diameter error on the tree
// phantoms of the tests (straight and curved, point spread 0.5 and 1 voxel). It writes the
// phantoms and their truth to OUT so that tools/bench/skimage_vessels.py measures the
// scikit-image peer (skeletonize + distance transform) on the same volumes at the same threshold.
//
//   bench_analysis --avm PATH --out DIR [--repeats 5] [--threads 2] [--thin-vessels 1|0] [--rescue 1|0]
//
// --thin-vessels 0 runs the analysis without its thin-vessel step (analysis/thin_vessels.h), as
// before it, for a comparison on the same machine; --rescue 0 without the centrelines' rescue
// of hidden branches (centreline.h, step 5).
// Prints one JSON object: per step the min and median milliseconds over the repeats (after one
// warm-up run), and per phantom branch the true and measured mean diameters.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_stat.h"

#include "analysis/vessel_analysis.h"
#include "io/nifti_writer.h"
#include "io/output_file.h"
#include "io/volume_reader.h"
#include "unit/analysis/analysis_test_util.h"

using namespace af;

namespace {

using bench::Stat;

nlohmann::json benchAvm(const Volume& volume, int repeats, int threads, const analysis::VesselAnalysisOptions& options) {
  analysis::VesselAnalysisOptions o = options;
  o.threads = threads;
  Stat seg, wall, mesh, thin, centre, cross, sten, aneu, total, segOnly;
  nlohmann::json out;
  for (int r = 0; r <= repeats; ++r) {
    auto a = analysis::analyzeVessels(volume, o);
    if (!a.ok()) return {{"error", a.error().message}};
    seg::VesselSegmentationOptions so;
    so.threads = threads;
    auto s = seg::segmentVessels(volume, so);
    if (!s.ok()) return {{"error", s.error().message}};
    if (r == 0) {
      int branches = 0;
      for (const auto& n : a->graph.nodes) branches += n.kind == analysis::NodeKind::Branch;
      size_t points = 0;
      for (const auto& sgm : a->graph.segments) points += sgm.pointsMm.size();
      out = {{"segments", a->graph.segments.size()}, {"branch_points", branches}, {"centreline_points", points},
             {"vessel_voxels", a->segmentation.hysteresis.vesselVoxels}, {"thin_vessel_voxels", a->thin.addedVoxels},
             {"thin_vessel_threshold", a->thin.threshold}, {"lower", a->segmentation.lower},
             {"psf_sigma_mm", a->measures.psfSigmaMm}, {"stenoses", a->stenoses.size()},
             {"stenoses_below_resolution", std::count_if(a->stenoses.begin(), a->stenoses.end(),
                                                         [](const analysis::Stenosis& st) { return st.belowResolution; })},
             {"aneurysms", a->aneurysms.size()},
             {"volume_mm3", a->volumeMm3}, {"triangles", a->segmentation.mesh.triangleCount()},
             {"uniform_background", a->segmentation.uniformBackground},
             {"segmentation_alone_uniform_background", s->uniformBackground}};
      continue;  // warm-up
    }
    seg.v.push_back(a->segmentationMs);
    wall.v.push_back(a->segmentation.backgroundMs);
    mesh.v.push_back(a->segmentation.meshMs);
    thin.v.push_back(a->thinVesselMs);
    centre.v.push_back(a->centrelineMs);
    cross.v.push_back(a->crossSectionMs);
    sten.v.push_back(a->stenosisMs);
    aneu.v.push_back(a->aneurysmMs);
    total.v.push_back(a->totalMs);
    segOnly.v.push_back(s->totalMs);
  }
  out["segmentation"] = seg.json();
  out["wall_field"] = wall.json();
  out["mesh"] = mesh.json();
  out["thin_vessels"] = thin.json();
  out["centrelines"] = centre.json();
  out["cross_sections"] = cross.json();
  out["stenoses_step"] = sten.json();
  out["aneurysms_step"] = aneu.json();
  out["total"] = total.json();
  out["segmentation_and_mesh_alone"] = segOnly.json();
  out["threads"] = threads;
  return out;
}

nlohmann::json benchPhantoms(const std::string& dir, int threads, const analysis::VesselAnalysisOptions& options) {
  nlohmann::json cases = nlohmann::json::array();
  for (bool curved : {false, true})
    for (double psf : {0.5, 1.0}) {
      const test::TreePhantom t = test::diameterTreePhantom(curved, psf, 11);
      const Volume v = test::makeTubePhantom(t.spec);
      const std::string name = std::string(curved ? "curved" : "straight") + "_psf" + (psf == 0.5 ? "05" : "10");
      const std::string path = dir + "/tree_" + name + ".nii.gz";
      if (auto w = io::writeNifti(v, path); !w.ok()) return {{"error", w.error().message}};
      analysis::VesselAnalysisOptions o = options;
      o.threads = threads;
      auto a = analysis::analyzeVessels(v, o);
      if (!a.ok()) return {{"error", a.error().message}};
      nlohmann::json branches = nlohmann::json::array();
      for (int b = -1; b < int(t.branches.size()); ++b) {
        const std::vector<Vec3>& axis = b < 0 ? t.trunk : t.branches[size_t(b)];
        const double r = b < 0 ? t.trunkRadiusMm : t.branchRadiiMm[size_t(b)];
        const auto pts = test::pointsNear(*a, axis, std::max(1.0, b < 0 ? 2.0 : r),
                                          [&](const Vec3& p) { return test::diameterSamplePoint(t, b, p); });
        nlohmann::json axisJson = nlohmann::json::array();
        for (const Vec3& p : axis) axisJson.push_back({p.x, p.y, p.z});
        branches.push_back({{"branch", b}, {"true_diameter_mm", 2.0 * r}, {"points", pts.size()},
                            {"measured_diameter_mm", test::meanDiameter(*a, pts)}, {"axis_mm", axisJson},
                            {"reach_mm", std::max(1.0, b < 0 ? 2.0 : r)}});
      }
      nlohmann::json c = {{"case", name}, {"volume", path}, {"lower", a->segmentation.lower},
                          {"psf_voxels", psf}, {"curved", curved}, {"psf_sigma_mm", a->measures.psfSigmaMm},
                          {"milliseconds", a->totalMs}, {"trunk_y", t.trunkY}, {"trunk_radius_mm", t.trunkRadiusMm},
                          {"branches", branches}};
      if (auto w = io::writeFileAtomically(dir + "/tree_" + name + "_truth.json", c.dump(1)); !w.ok())
        return {{"error", w.error().message}};
      for (auto& br : c["branches"]) br.erase("axis_mm");
      cases.push_back(c);
    }
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  std::string avm, out = ".";
  int repeats = 5, threads = 2;
  analysis::VesselAnalysisOptions o;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--avm")) avm = argv[i + 1];
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    else if (!std::strcmp(argv[i], "--repeats")) repeats = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--thin-vessels")) o.thinVessels = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--rescue")) o.centrelines.rescueHidden = std::atoi(argv[i + 1]) != 0;
    else {
      std::fprintf(stderr, "bench_analysis: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  nlohmann::json r;
  if (!avm.empty()) {
    auto v = io::readVolume(avm);
    if (!v.ok()) {
      std::fprintf(stderr, "bench_analysis: %s\n", v.error().message.c_str());
      return 1;
    }
    r["avm_angio"] = benchAvm(*v, repeats, threads, o);
  }
  r["thin_vessels"] = o.thinVessels;
  r["rescue"] = o.centrelines.rescueHidden;
  r["phantoms"] = benchPhantoms(out, threads, o);
  std::cout << r.dump(2) << std::endl;
  return 0;
}

// The vessel analysis end to end on the clinical AVM angiography of ../shared/data (a
// shared-data test: skipped, loudly, when the folder is missing).
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/centreline_json.h"
#include "analysis/report_json.h"
#include "analysis/vessel_analysis.h"
#include "core/mesh_topology.h"
#include "io/volume_reader.h"
#include "support/test_paths.h"

using namespace af;

TEST_CASE("avm_angio: the whole vessel analysis runs end to end", "[analysis][shared_data]") {
  AF_REQUIRE_SHARED_DATA();
  auto volume = io::readVolume(af::test::sharedDataFile("avm_angio.nii.gz"));
  REQUIRE(volume.ok());
  auto a = analysis::analyzeVessels(*volume, {});
  REQUIRE(a.ok());
  int branches = 0;
  for (const auto& n : a->graph.nodes) branches += n.kind == analysis::NodeKind::Branch;
  INFO("segments " << a->graph.segments.size() << ", branch points " << branches << ", psf sigma "
                   << a->measures.psfSigmaMm << " mm, volume " << a->volumeMm3 << " mm3, stenoses " << a->stenoses.size()
                   << ", aneurysms " << a->aneurysms.size() << ", total " << a->totalMs << " ms");
  CHECK(a->graph.segments.size() > 50);
  CHECK(branches > 20);
  CHECK(a->measures.psfSigmaMm > 0.0);
  CHECK(a->measures.psfSigmaMm < 2.0);
  CHECK(a->volumeMm3 > 1000.0);
  // The thin-vessel labels (a copy of the grid) are not kept once the centrelines are traced.
  CHECK(a->thin.labels.voxelCount() == 0);
  const MeshTopology t = analyzeTopology(a->segmentation.mesh);
  CHECK(t.watertight());
  CHECK(t.consistentlyOriented());
  // Every measure finite and plausible for cerebral vessels (the nidus and sacs included).
  for (size_t s = 0; s < a->graph.segments.size(); ++s)
    for (size_t i = 0; i < a->graph.segments[s].pointsMm.size(); ++i) {
      const auto& cs = a->measures.segments[s][i];
      REQUIRE(std::isfinite(cs.meanDiameterMm));
      REQUIRE(cs.minDiameterMm <= cs.meanDiameterMm + 1e-9);
      REQUIRE(cs.meanDiameterMm <= cs.maxDiameterMm + 1e-9);
      REQUIRE(cs.meanDiameterMm > 0.0);
      REQUIRE(cs.meanDiameterMm < 40.0);
    }
  for (const auto& st : a->stenoses) {
    CHECK(st.degreePercent >= 20.0);
    CHECK(st.degreePercent < 100.0);
    CHECK(st.lengthMm > 0.0);
  }
  // The centrelines file the fly-through reads comes back identical.
  const std::string dir = af::test::makeTempDir("avm_analysis");
  REQUIRE(analysis::writeCentrelines(a->graph, dir + "/lines.json").ok());
  auto back = analysis::readCentrelines(dir + "/lines.json");
  REQUIRE(back.ok());
  CHECK(analysis::centrelinesJson(*back).dump() == analysis::centrelinesJson(a->graph).dump());
}

TEST_CASE("avm_angio: the thin-vessel step adds vessel-long branches, not a flood of noise", "[analysis][shared_data][thin]") {
  AF_REQUIRE_SHARED_DATA();
  auto volume = io::readVolume(af::test::sharedDataFile("avm_angio.nii.gz"));
  REQUIRE(volume.ok());
  analysis::VesselAnalysisOptions without;
  without.thinVessels = false;
  auto before = analysis::analyzeVessels(*volume, without);
  auto after = analysis::analyzeVessels(*volume, {});
  REQUIRE(before.ok());
  REQUIRE(after.ok());
  // Measured (thin-branches): 7699 voxels added to 262432 selected, 1329 segments become 1745
  // (about 250 new branches, 6 mm long in the median, and the segments they split), those under
  // 2 mm 211 -> 272. A flood of noise ridges would add voxels by the ten thousand and segments a
  // few voxels long: at most a tenth more voxels, half more segments, a quarter of them short.
  const int64_t selected = after->segmentation.hysteresis.vesselVoxels;
  auto shortSegments = [](const analysis::CentrelineGraph& g) {
    int n = 0;
    for (const auto& s : g.segments) n += analysis::segmentLengthMm(s) < 2.0;
    return n;
  };
  INFO(after->thin.addedVoxels << " voxels added to " << selected << "; segments " << before->graph.segments.size() << " -> "
                               << after->graph.segments.size() << ", under 2 mm " << shortSegments(before->graph) << " -> "
                               << shortSegments(after->graph) << "; threshold " << after->thin.threshold);
  CHECK(after->thin.addedVoxels > 0);
  CHECK(after->thin.addedVoxels < selected / 10);
  CHECK(after->graph.segments.size() < before->graph.segments.size() * 3 / 2);
  CHECK(shortSegments(after->graph) < shortSegments(before->graph) + int(after->graph.segments.size() - before->graph.segments.size()) / 4);
}

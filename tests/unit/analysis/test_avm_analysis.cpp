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

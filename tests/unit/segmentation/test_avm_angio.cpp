// The clinical AVM angiography of ../shared/data (a shared-data test: skipped, loudly, when the
// folder is missing).
#include <catch2/catch.hpp>

#include "core/mesh_topology.h"
#include "io/volume_reader.h"
#include "segmentation/vessel_pipeline.h"
#include "support/test_paths.h"

using namespace af;
using namespace af::seg;

TEST_CASE("avm_angio gives a watertight, manifold, outward mesh of the vessel tree", "[pipeline][shared_data]") {
  AF_REQUIRE_SHARED_DATA();
  const std::string path = af::test::sharedDataFile("avm_angio.nii.gz");
  auto volume = io::readVolume(path);
  REQUIRE(volume.ok());
  auto seg = segmentVessels(*volume, {});
  REQUIRE(seg.ok());
  INFO("lower " << seg->lower << " upper " << seg->upper << " vessel voxels " << seg->hysteresis.vesselVoxels);
  // Background is 0 and the vessel lumen mode is ~430 (scl_slope 2.2).
  CHECK(seg->lower > 150.0);
  CHECK(seg->upper < 430.0);
  CHECK(seg->hysteresis.vesselVoxels > 50000);
  const MeshTopology t = analyzeTopology(seg->mesh);
  INFO("triangles " << t.triangles << " components " << t.components << " euler " << t.eulerCharacteristic);
  CHECK(t.triangles > 100000);
  CHECK(t.watertight());
  CHECK(t.consistentlyOriented());
  CHECK(t.unreferencedVertices == 0);
  CHECK(enclosedVolumeMm3(seg->mesh) > 0.0);
  // The hysteresis keeps only components holding a sure voxel, so the vessel tree is a few
  // large pieces rather than noise speckles.
  CHECK(t.components < 200);
}

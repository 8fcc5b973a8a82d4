// The pipeline on the seeded 3DRA phantom of engine/sim: its ground-truth vessel mask and
// centrelines judge the automatic thresholds, the hysteresis and the mesh.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdlib>

#include "core/mesh_topology.h"
#include "segmentation/connected_components.h"
#include "segmentation/vessel_pipeline.h"
#include "sim/phantom.h"

using namespace af;
using namespace af::seg;

namespace {

const sim::Phantom& phantom256() {
  static const sim::Phantom ph = [] {
    sim::PhantomOptions o;
    o.size = std::getenv("AF_SEG_PHANTOM") ? std::atoi(std::getenv("AF_SEG_PHANTOM")) : 256;
    auto r = sim::generatePhantom(o);
    REQUIRE(r.ok());
    return std::move(r).value();
  }();
  return ph;
}

double dice(const Volume& a, const Volume& b) {
  const uint8_t *x = a.data<uint8_t>(), *y = b.data<uint8_t>();
  int64_t both = 0, na = 0, nb = 0;
  for (int64_t i = 0; i < a.voxelCount(); ++i) {
    const bool p = x[i] != 0, q = y[i] != 0;
    both += p && q;
    na += p;
    nb += q;
  }
  return 2.0 * double(both) / double(na + nb);
}

}  // namespace

TEST_CASE("on the 3DRA phantom the automatic segmentation matches the ground-truth vessel mask", "[pipeline][phantom]") {
  const sim::Phantom& ph = phantom256();
  auto seg = segmentVessels(ph.volume, {});
  REQUIRE(seg.ok());
  INFO("lower " << seg->lower << " upper " << seg->upper << " vessel voxels " << seg->hysteresis.vesselVoxels);
  // Bone (1050-1400) must stay below the lower threshold, full contrast (2200-2600) above upper.
  CHECK(seg->lower > 1450.0);
  CHECK(seg->upper < 2200.0);
  const double d = dice(seg->hysteresis.labels, ph.vesselMask);
  INFO("Dice " << d);
  CHECK(d > 0.95);

  const MeshTopology t = analyzeTopology(seg->mesh);
  CHECK(t.consistentlyOriented());
  CHECK(enclosedVolumeMm3(seg->mesh) > 0.0);
}

TEST_CASE("vessels down to 1 mm radius stay connected to the vessel tree", "[pipeline][phantom]") {
  const sim::Phantom& ph = phantom256();
  auto seg = segmentVessels(ph.volume, {});
  REQUIRE(seg.ok());
  auto cc = connectedComponents(seg->hysteresis.labels, Connectivity::Corners26);
  REQUIRE(cc.ok());
  const uint32_t largest = uint32_t(cc->largest());
  const Volume& v = ph.volume;
  int64_t points = 0, inLargest = 0;
  for (const sim::VesselSegment& s : ph.anatomy.vessels.segments)
    for (size_t p = 0; p < s.pointsMm.size(); ++p) {
      if (s.radiiMm[p] < 1.0) continue;
      const Vec3 c = transformPoint(glm::inverse(ph.fixedFromVoxel), s.pointsMm[p]);
      std::array<int64_t, 3> ijk{};
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        ijk[a] = int64_t(std::llround(c[a]));
        inside = inside && ijk[a] >= 1 && ijk[a] + 1 < v.dims()[a];
      }
      if (!inside) continue;
      ++points;
      inLargest += cc->labelOf[size_t(v.index(ijk[0], ijk[1], ijk[2]))] == largest;
    }
  INFO("components " << cc->count() << ", centreline points with r >= 1 mm: " << points << ", in the largest: " << inLargest);
  REQUIRE(points > 100);
  CHECK(inLargest == points);
}

TEST_CASE("a volume holding NaN voxels is refused before any threshold, naming the first one", "[pipeline]") {
  // Issue 18: NaN voxels passed every comparison, reached the mesh as NaN vertices and were
  // reported against the output mesh file.
  Volume v = Volume::create({8, 8, 8}, VoxelType::Float32, Mat4(1.0)).value();
  float* p = v.data<float>();
  for (int i = 0; i < 512; ++i) p[i] = float(i % 7);
  p[1 + 2 * 8 + 3 * 64] = std::nanf("");
  p[500] = INFINITY;
  seg::VesselSegmentationOptions o;
  o.lower = 2.0;
  o.upper = 5.0;
  const auto r = seg::segmentVessels(v, o);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("2 NaN or infinite voxels") && Catch::Contains("voxel (1, 2, 3)"));
}

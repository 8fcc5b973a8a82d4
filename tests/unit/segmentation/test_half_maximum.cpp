// The wall at the half-maximum (issue 14): on a clean two-class volume the automatic thresholds
// must not take the partial-volume edges for a tissue class, and the mesh must sit half-way
// between the lumen and its local background wherever that background lies.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/mesh_topology.h"
#include "segmentation/half_maximum.h"
#include "segmentation/vessel_pipeline.h"
#include "unit/analysis/tube_phantom.h"

using namespace af;
using namespace af::seg;
using namespace af::test;

namespace {

// Mean distance of the mesh's vertices from a straight axis along x, over vertices with x in
// [x0, x1].
double meanVertexRadius(const Mesh& mesh, double y, double z, double x0, double x1) {
  double sum = 0.0;
  int64_t n = 0;
  for (const auto& v : mesh.positionsMm) {
    if (v.x < x0 || v.x > x1) continue;
    sum += std::hypot(double(v.y) - y, double(v.z) - z);
    ++n;
  }
  return n ? sum / double(n) : 0.0;
}

}  // namespace

TEST_CASE("a clean two-class volume: no tissue class from partial-volume edges, the 6 mm vessel's wall and volume right",
          "[thresholds][half_maximum]") {
  for (double psf : {0.5, 1.0}) {
    TubePhantomSpec s;
    s.dims = Dims3{80, 40, 40};
    s.spacingMm = 0.5;
    s.background = 0.0;
    s.lumen = 1000.0;
    s.psfSigmaVoxels = psf;
    s.noiseSigma = 20.0;
    const std::vector<Vec3> axis = arcPolyline(Vec3(-5.0, 9.75, 9.75), Vec3(1, 0, 0), Vec3(0, 1, 0), 50.0, 0.0, 0.5);
    s.tubes.push_back({axis, std::vector<double>(axis.size(), 3.0)});
    const Volume v = makeTubePhantom(s);
    auto t = automaticThresholds(v);
    REQUIRE(t.ok());
    INFO("psf " << psf << " voxels: lower " << t->lower << " upper " << t->upper << " vessel mode " << t->vesselValue
                << " tissue mode " << t->tissueModeFound << " at " << t->tissueValue);
    CHECK_FALSE(t->tissueModeFound);
    CHECK(t->vesselValue == Approx(1000.0).margin(30.0));
    CHECK(t->lower == Approx(500.0).margin(30.0));

    auto seg = segmentVessels(v, {});
    REQUIRE(seg.ok());
    REQUIRE(seg->wallAtHalfMaximum);
    const double truth = kPi * 9.0 * double(s.dims.x) * s.spacingMm;  // the tube between the outer voxel faces
    const double volume = enclosedVolumeMm3(seg->mesh);
    const double radius = meanVertexRadius(seg->mesh, 9.75, 9.75, 5.0, 35.0);
    INFO("volume " << volume << " mm3 (true " << truth << "), mean wall radius " << radius << " mm (true 3)");
    // The half-maximum contour of a blurred disk lies inside it by about sigma^2 / 2R (its
    // curvature): 0.4 % of the radius at 0.5 voxel, 1.5 % at 1 voxel (sigma 0.52 mm with the
    // voxel's own width), twice that in area. The analysis corrects diameters for it
    // (analysis/blurred_disk.h); the mesh stays at the half-maximum.
    CHECK(volume == Approx(truth).epsilon(psf < 0.75 ? 0.02 : 0.04));
    CHECK(std::abs(radius - 3.0) < (psf < 0.75 ? 0.01 : 0.025) * 3.0);
    CHECK(analyzeTopology(seg->mesh).watertight());
  }
}

TEST_CASE("the wall follows the local background: half-way to the lumen beside bone as in soft tissue",
          "[half_maximum]") {
  // Background 100 for x < 26 mm and 500 (bone-like, below the lower threshold) beyond, lumen
  // 1100, a 4 mm tube along x through both.
  TubePhantomSpec s;
  s.dims = Dims3{80, 40, 40};
  s.spacingMm = 0.5;
  s.background = 0.0;
  s.lumen = 1000.0;
  s.psfSigmaVoxels = 0.7;
  s.noiseSigma = 0.0;
  const std::vector<Vec3> axis = arcPolyline(Vec3(-5.0, 9.75, 9.75), Vec3(1, 0, 0), Vec3(0, 1, 0), 50.0, 0.0, 0.5);
  s.tubes.push_back({axis, std::vector<double>(axis.size(), 4.0)});
  Volume v = makeTubePhantom(s);
  // Add the background step outside the lumen: value = b(x) + (1100 - b(x)) * coverage, with
  // coverage = v / 1000 from the noise-free phantom.
  float* f = v.data<float>();
  uint64_t state = 77;
  for (int64_t k = 0; k < s.dims.z; ++k)
    for (int64_t j = 0; j < s.dims.y; ++j)
      for (int64_t i = 0; i < s.dims.x; ++i) {
        const double b = double(i) * s.spacingMm < 26.0 ? 100.0 : 500.0;
        const int64_t idx = v.index(i, j, k);
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const double noise = 15.0 * (double(state >> 11) * 0x1.0p-53 - 0.5) * 3.46;  // uniform, sigma 15
        f[idx] = float(b + (1100.0 - b) * double(f[idx]) / 1000.0 + noise);
      }
  auto seg = segmentVessels(v, {});
  REQUIRE(seg.ok());
  REQUIRE(seg->wallAtHalfMaximum);
  const double soft = meanVertexRadius(seg->mesh, 9.75, 9.75, 4.0, 18.0);
  const double bone = meanVertexRadius(seg->mesh, 9.75, 9.75, 29.0, 37.0);
  INFO("lower " << seg->lower << "; wall radius beside soft tissue " << soft << " mm, beside bone " << bone << " mm (true 4)");
  CHECK(std::abs(soft - 4.0) < 0.1);
  CHECK(std::abs(bone - 4.0) < 0.1);

  // The same volume with the wall at the (global) lower threshold: too far out beside bone.
  VesselSegmentationOptions old;
  old.halfMaximumWall = false;
  auto atThreshold = segmentVessels(v, old);
  REQUIRE(atThreshold.ok());
  const double boneOld = meanVertexRadius(atThreshold->mesh, 9.75, 9.75, 29.0, 37.0);
  INFO("at the lower threshold beside bone: " << boneOld << " mm");
  CHECK(std::abs(boneOld - 4.0) > 2.0 * std::abs(bone - 4.0));
}

TEST_CASE("the local background and the half-maximum field refuse bad input", "[half_maximum][errors]") {
  CHECK_FALSE(estimateLocalBackground(Volume(), 1.0, 0.0).ok());
  TubePhantomSpec s;
  s.dims = Dims3{8, 8, 8};
  const Volume v = makeTubePhantom(s);
  HalfMaximumOptions bad;
  bad.blockVoxels = 1;
  auto r = estimateLocalBackground(v, 1.0, 0.0, bad);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("block") != std::string::npos);
  auto bg = estimateLocalBackground(v, 500.0, 100.0);
  REQUIRE(bg.ok());
  CHECK(bg->values.front() == Approx(100.0));
  CHECK_FALSE(halfMaximumField(v, *bg, std::nan("")).ok());
  ThresholdOptions to;
  to.selectionFraction = 1.5;
  auto t = automaticThresholds(v, to);
  REQUIRE_FALSE(t.ok());
  CHECK(t.error().message.find("selection fraction") != std::string::npos);
}

// Timing of the reference renderer (hidden: run `test_render_reference "[.bench]"`): a 256 x 256
// DVR of a 128^3 head-like volume at 0.1 mm, the size the benchmarks score GPU images at.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <iostream>

#include "reference_test_util.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference;
using namespace af::render::reference::test;

namespace {

// Air, a 6 mm skull shell of 1000 HU and brain of 30..50 HU varying smoothly, in 1 mm voxels.
Volume headLike() {
  const Mat4 grid = Volume::axisAlignedWorldFromVoxel(Vec3(1.0), Vec3(-63.5));
  auto created = Volume::create({128, 128, 128}, VoxelType::Int16, grid);
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  for (int64_t k = 0; k < 128; ++k)
    for (int64_t j = 0; j < 128; ++j)
      for (int64_t i = 0; i < 128; ++i) {
        const Vec3 x = transformPoint(grid, Vec3(i, j, k));
        const double r = glm::length(x / Vec3(60.0, 62.0, 58.0));
        const double brain = 40.0 + 10.0 * std::sin(0.2 * x.x) * std::cos(0.15 * x.y + 0.1 * x.z);
        v.setStored(v.index(i, j, k), r > 1.0 ? -1000.0 : (r > 0.9 ? 1000.0 : brain));
      }
  return v;
}

void timeOne(const char* what, const Volume& v, const VolumeRenderSettings& s) {
  geometry::OrbitParams p;
  p.fitRadiusMm = 64.0;
  p.width = 256;
  p.height = 256;
  p.azimuthDeg = 30.0;
  p.elevationDeg = 20.0;
  auto cam = geometry::makeOrbitCamera(p);
  REQUIRE(cam.ok());
  ReferenceStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  auto img = referenceVolumeRender(v, **cam, s, 256, 256, {}, &stats);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(img.ok());
  std::cout << what << ": " << seconds << " s, " << stats.samples << " samples on " << stats.raysHit
            << " rays, " << double(stats.samples) / seconds / 1e6 << " M samples/s\n";
}

}  // namespace

TEST_CASE("reference DVR timing, 256 x 256 of 128^3 at 0.1 mm", "[.bench]") {
  const Volume v = headLike();
  VolumeRenderSettings s;
  s.stepMm = 0.1;
  s.transferFunction = TransferFunction::ctSoftTissuePreset();
  timeOne("dvr post linear", v, s);
  s.shading = true;
  timeOne("dvr post linear shaded", v, s);
  s.shading = false;
  s.mode = CompositeMode::Mip;
  timeOne("mip linear", v, s);
}

// GPU DRR through the C-arm geometry (render::perspectiveFromCarm) against the double-precision
// CPU reference ray marcher with the same set-up, for the poses of issue 3.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/perspective_projection.h"
#include "geometry/carm_geometry.h"
#include "gpu/gpu_fixture.h"
#include "render/drr_geometry.h"
#include "render/drr_renderer.h"
#include "sim/phantom.h"
#include "vk/volume_texture.h"

using namespace af;

TEST_CASE("GPU DRR through C-arm poses matches the CPU reference", "[gpu][drr][carm]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  // The CT head phantom on a 64-voxel grid (3.6 mm voxels): skull, soft tissue, air outside.
  sim::PhantomOptions options;
  options.kind = sim::PhantomKind::Ct;
  options.size = 64;
  options.withNoise = false;
  const sim::Phantom ct = sim::generatePhantom(options).value();
  auto tex = vk::uploadVolume(ctx, ct.volume);
  REQUIRE(tex.ok());
  auto drr = render::DrrRenderer::create(ctx);
  REQUIRE(drr.ok());
  const auto att = AttenuationMap::fromHounsfield();

  struct PoseCase {
    const char* name;
    double primary, secondary;
  };
  for (const PoseCase c : {PoseCase{"AP 0/0", 0, 0}, PoseCase{"LAO 90", 90, 0}, PoseCase{"CRA 30", 0, 30},
                           PoseCase{"LAO 30 CRA 20", 30, 20}}) {
    geometry::CarmPose pose;
    pose.primaryDeg = c.primary;
    pose.secondaryDeg = c.secondary;
    pose.detectorWidthPx = 128;
    pose.detectorHeightPx = 112;
    pose.pixelPitchMm = {3.0, 3.0};  // 384 mm panel: the whole head at magnification 1.5
    const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose).value();
    const PerspectiveProjection p = render::perspectiveFromCarm(g, 1.0);
    const Image cpu = referenceLineIntegrals(ct.volume, p, att);
    const Image gpuImage = drr->lineIntegrals(*tex, ct.volume.voxelFromWorld(), p, att).value();
    double maxError = 0.0, maxValue = 0.0, sumError = 0.0;
    for (size_t i = 0; i < cpu.pixels.size(); ++i) {
      const double e = std::abs(double(cpu.pixels[i]) - gpuImage.pixels[i]);
      maxError = std::max(maxError, e);
      sumError += e;
      maxValue = std::max(maxValue, double(cpu.pixels[i]));
    }
    // Same sample positions in float vs double. Measured on lavapipe: max 6e-6 of the largest
    // depth. Bound: 0.1% per pixel and 0.01% on average, leaving room for GPUs that filter with
    // 8-bit weights (tests/gpu/test_drr.cpp) while far below what a wrong ray would give.
    INFO(c.name << ": max error " << maxError << ", mean " << sumError / double(cpu.pixels.size()) << ", max depth "
                << maxValue);
    CHECK(maxValue > 2.0);
    CHECK(maxError <= 1e-3 * maxValue);
    CHECK(sumError / double(cpu.pixels.size()) <= 1e-4 * maxValue);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

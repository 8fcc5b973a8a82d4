// GPU DRR line integrals against the double-precision CPU reference and a closed form.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/perspective_projection.h"
#include "gpu/fusion_scene.h"
#include "gpu/gpu_fixture.h"
#include "render/drr_renderer.h"
#include "vk/volume_texture.h"

using namespace af;

namespace {

// A cone-beam set-up looking along +y at a volume centred on the origin.
PerspectiveProjection frontalProjection(int width, int height, double pixelMm, double stepMm) {
  PerspectiveProjection p;
  p.width = width;
  p.height = height;
  p.sourceMm = {0, -600, 0};
  p.duMm = {-pixelMm, 0, 0};
  p.dvMm = {0, 0, -pixelMm};
  p.pixelOriginMm = Vec3(0, 600, 0) - p.duMm * (0.5 * (width - 1)) - p.dvMm * (0.5 * (height - 1));
  p.stepMm = stepMm;
  return p;
}

}  // namespace

TEST_CASE("DRR of a uniform block equals mu times the chord length", "[gpu][drr]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  // 40 mm cube of water (0 HU) in air (-1000 HU): the central ray crosses 40 mm of water.
  Volume v = Volume::create({40, 40, 40}, VoxelType::Int16, Volume::axisAlignedWorldFromVoxel({1, 1, 1}, {-19.5, -19.5, -19.5})).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.setStored(i, 0.0);
  auto tex = vk::uploadVolume(ctx, v);
  REQUIRE(tex.ok());
  auto drr = render::DrrRenderer::create(ctx);
  REQUIRE(drr.ok());
  const auto att = AttenuationMap::fromHounsfield(0.02);
  const PerspectiveProjection p = frontalProjection(33, 33, 1.0, 0.5);
  const Image image = drr->lineIntegrals(*tex, v.voxelFromWorld(), p, att).value();
  // Centre pixel: the ray runs along y through x = z = 0 for 40 mm.
  CHECK(image.at(16, 16) == Approx(0.02 * 40.0).epsilon(1e-4));
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU DRR matches the CPU reference on an oblique anisotropic volume", "[gpu][drr]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const Volume v = test::obliqueShellVolume();
  auto tex = vk::uploadVolume(ctx, v);
  REQUIRE(tex.ok());
  auto drr = render::DrrRenderer::create(ctx);
  REQUIRE(drr.ok());
  const auto att = AttenuationMap::fromHounsfield();
  for (double step : {1.0, 0.5, 0.25}) {
    const PerspectiveProjection p = frontalProjection(64, 56, 1.2, step);
    const Image cpu = referenceLineIntegrals(v, p, att);
    const Image gpuImage = drr->lineIntegrals(*tex, v.voxelFromWorld(), p, att).value();
    double maxError = 0.0, maxValue = 0.0;
    for (size_t i = 0; i < cpu.pixels.size(); ++i) {
      maxError = std::max(maxError, double(std::abs(cpu.pixels[i] - gpuImage.pixels[i])));
      maxValue = std::max(maxValue, double(cpu.pixels[i]));
    }
    // Same sample positions; differences come from float positions (a ray whose sub-interval
    // count N differs by one between float and double changes the midpoint set) and the
    // sampler's 8-bit weight precision. Bound: 0.5% of the largest optical depth.
    INFO("step " << step << " max error " << maxError << " of " << maxValue);
    CHECK(maxValue > 0.5);
    CHECK(maxError <= 5e-3 * maxValue);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("a DRR whose rays need more samples than the device's loops run is refused", "[gpu][drr][limit]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  // An 800 mm cube (a whole-body field): corner to corner 1386 mm, 138600 samples at 0.01 mm,
  // more than llvmpipe's 65535 loop iterations; 0.05 mm (27700) runs.
  Volume v = Volume::create({40, 40, 40}, VoxelType::Int16, Volume::axisAlignedWorldFromVoxel({20, 20, 20}, {-390, -390, -390})).value();
  auto tex = vk::uploadVolume(ctx, v);
  REQUIRE(tex.ok());
  auto drr = render::DrrRenderer::create(ctx);
  REQUIRE(drr.ok());
  const auto att = AttenuationMap::fromHounsfield(0.02);
  PerspectiveProjection p = frontalProjection(8, 8, 1.0, 0.05);
  p.sourceMm = {0, -1600, 0};
  CHECK(drr->lineIntegrals(*tex, v.voxelFromWorld(), p, att).ok());
  p.stepMm = 0.01;
  auto refused = drr->lineIntegrals(*tex, v.voxelFromWorld(), p, att);
  test::checkRefusedAtLoopLimit(refused);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

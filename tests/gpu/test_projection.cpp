// GPU parallel projections (MIP, MinIP, mean) against the double-precision CPU reference.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/parallel_projection.h"
#include "gpu/gpu_fixture.h"
#include "render/projection_renderer.h"
#include "vk/volume_texture.h"

using namespace af;

namespace {

// A smooth field plus bright and dark blobs on an oblique, anisotropic grid, so that the test
// exercises the world-to-texture mapping and not just an identity case.
Volume makeTestVolume(VoxelType type, double slope, double intercept) {
  Mat4 worldFromVoxel = rigidFromRotationVector({0.2, -0.3, 0.5}, {-12.0, 7.0, 30.0}) *
                        Volume::axisAlignedWorldFromVoxel({0.8, 0.9, 1.7}, {0, 0, 0});
  Volume v = Volume::create({41, 37, 23}, type, worldFromVoxel, slope, intercept).value();
  const double maxStored = type == VoxelType::UInt8 ? 250.0 : 3000.0;
  const double minStored = type == VoxelType::Int16 ? -1000.0 : 0.0;
  for (int k = 0; k < 23; ++k)
    for (int j = 0; j < 37; ++j)
      for (int i = 0; i < 41; ++i) {
        double f = 0.5 + 0.25 * std::sin(0.3 * i) * std::cos(0.2 * j + 0.1 * k);
        const double d1 = std::hypot(i - 12.0, j - 20.0, k - 8.0), d2 = std::hypot(i - 30.0, j - 9.0, k - 15.0);
        f += 0.45 * std::exp(-d1 * d1 / 6.0) - 0.45 * std::exp(-d2 * d2 / 10.0);
        v.setStored(v.index(i, j, k), minStored + std::clamp(f, 0.0, 1.0) * (maxStored - minStored));
      }
  return v;
}

double maxAbsDifference(const Image& a, const Image& b) {
  double e = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) e = std::max(e, std::abs(double(a.pixels[i]) - b.pixels[i]));
  return e;
}

}  // namespace

TEST_CASE("GPU projections match the CPU reference for every voxel type, mode and direction",
          "[gpu][projection]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  auto renderer = render::ProjectionRenderer::create(ctx);
  REQUIRE(renderer.ok());

  struct TypeCase { VoxelType type; double slope, intercept; };
  const TypeCase types[] = {{VoxelType::UInt8, 2.25, -10.0}, {VoxelType::UInt16, 1.0, 0.0},
                            {VoxelType::Int16, 1.0, -1024.0}, {VoxelType::Float32, 0.5, 3.0}};
  const Vec3 directions[] = {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {0.3, -0.8, 0.52}, {-1, 1, 1}};
  for (const TypeCase& tc : types) {
    const Volume volume = makeTestVolume(tc.type, tc.slope, tc.intercept);
    auto tex = vk::uploadVolume(ctx, volume);
    REQUIRE(tex.ok());
    const ValueRange range = volume.valueRange();
    for (const Vec3& dir : directions)
      for (ProjectionMode mode : {ProjectionMode::Maximum, ProjectionMode::Minimum, ProjectionMode::Mean}) {
        auto setup = makeParallelProjection(volume, dir, {0, 0, 1}, 64, 48, 0.6);
        REQUIRE(setup.ok());
        const Image cpu = referenceProjection(volume, *setup, mode);
        auto gpuImage = renderer->render(*tex, *setup, mode);
        REQUIRE(gpuImage.ok());
        // Tolerance: the filter weights of a Vulkan sampler are only required to have 8 bits of
        // sub-texel precision, so a sample may differ from exact trilinear by up to 1/256 of the
        // largest neighbour difference; the field's neighbour differences stay below a quarter
        // of the range, giving 1e-3 of the range. Float storage adds ~1e-7 relative.
        const double tolerance = 1e-3 * (range.max - range.min);
        const double error = maxAbsDifference(cpu, *gpuImage);
        INFO("type " << voxelTypeName(tc.type) << " mode " << int(mode) << " dir " << dir.x << "," << dir.y
                     << "," << dir.z << " error " << error << " tolerance " << tolerance);
        CHECK(error <= tolerance);
      }
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("MIP of a single bright voxel lands at the projected pixel", "[gpu][projection]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  Volume volume = Volume::create({33, 33, 33}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel({1, 1, 1}, {-16, -16, -16})).value();
  volume.setStored(volume.index(20, 16, 10), 1000.0);  // world (4, 0, -6)
  auto tex = vk::uploadVolume(ctx, volume);
  REQUIRE(tex.ok());
  auto setup = makeParallelProjection(volume, {0, 1, 0}, {0, 0, 1}, 57, 57, 0.25);
  REQUIRE(setup.ok());
  auto renderer = render::ProjectionRenderer::create(ctx);
  REQUIRE(renderer.ok());
  const Image image = renderer->render(*tex, *setup, ProjectionMode::Maximum).value();
  int bestX = 0, bestY = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y) > image.at(bestX, bestY)) { bestX = x; bestY = y; }
  // Looking along +y with +z up, +x is to the right: the pixel of world (4, 0, -6) follows
  // from the plane origin and the per-pixel steps.
  const Vec3 rel = Vec3(4, 0, -6) - setup->originMm;
  const double px = glm::dot(rel, setup->duMm) / glm::dot(setup->duMm, setup->duMm);
  const double py = glm::dot(rel, setup->dvMm) / glm::dot(setup->dvMm, setup->dvMm);
  CHECK(setup->duMm.x > 0);
  CHECK(setup->dvMm.z < 0);
  CHECK(std::abs(bestX - px) <= 0.5);
  CHECK(std::abs(bestY - py) <= 0.5);
  CHECK(image.at(bestX, bestY) > 500.0f);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("a volume with NaN voxels is refused before upload", "[gpu][projection]") {
  AF_REQUIRE_GPU();
  Volume volume = Volume::create({4, 4, 4}, VoxelType::Float32, Mat4(1.0)).value();
  volume.data<float>()[5] = std::nanf("");
  auto tex = vk::uploadVolume(test::gpu(), volume);
  REQUIRE_FALSE(tex.ok());
  CHECK(tex.error().code == ErrorCode::NumericalFailure);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("a projection whose rays need more samples than the device's loops run is refused", "[gpu][projection][limit]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  Volume volume = Volume::create({33, 33, 33}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel({1, 1, 1}, {-16, -16, -16})).value();
  auto tex = vk::uploadVolume(ctx, volume);
  REQUIRE(tex.ok());
  auto renderer = render::ProjectionRenderer::create(ctx);
  REQUIRE(renderer.ok());
  auto setup = makeParallelProjection(volume, {0, 1, 0}, {0, 0, 1}, 8, 8, 0.25);
  REQUIRE(setup.ok());
  // 33 mm along y: 33000 samples at 0.001 mm run; 82500 at 0.0004 mm are more than
  // llvmpipe's 65535 loop iterations, which would end the ray short without an error.
  ParallelProjection fits = *setup, tooFine = *setup;
  fits.stepMm *= 0.001 / 0.25;
  tooFine.stepMm *= 0.0004 / 0.25;
  CHECK(renderer->render(*tex, fits, ProjectionMode::Maximum).ok());
  auto refused = renderer->render(*tex, tooFine, ProjectionMode::Maximum);
  test::checkRefusedAtLoopLimit(refused);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

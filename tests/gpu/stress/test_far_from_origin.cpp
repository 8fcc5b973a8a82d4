// Float coordinates far from the origin (issue 7): volumes, meshes and C-arms placed 1e5 mm
// from the world origin, where a float has a spacing of 0.0078 mm. Every GPU path must match
// its double CPU reference there as well as it does at the origin, and a scene translated by
// 1e5 mm must render the same image as the original.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/parallel_projection.h"
#include "core/perspective_projection.h"
#include "gpu/fusion_scene.h"
#include "gpu/gpu_fixture.h"
#include "registration/cpu_metric.h"
#include "registration/gpu_metric.h"
#include "render/drr_renderer.h"
#include "render/fusion_renderer.h"
#include "render/projection_renderer.h"
#include "vk/volume_texture.h"

using namespace af;

namespace {

const Vec3 kFar(1e5, -1e5, 1e5);

PerspectiveProjection frontalProjection(const Vec3& offset, double stepMm) {
  PerspectiveProjection p;
  p.width = 64;
  p.height = 56;
  p.sourceMm = offset + Vec3(0, -600, 0);
  p.duMm = {-1.2, 0, 0};
  p.dvMm = {0, 0, -1.2};
  p.pixelOriginMm = offset + Vec3(0, 600, 0) - p.duMm * (0.5 * (p.width - 1)) - p.dvMm * (0.5 * (p.height - 1));
  p.stepMm = stepMm;
  return p;
}

double maxAbs(const Image& a, const Image& b) {
  double e = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) e = std::max(e, std::abs(double(a.pixels[i]) - b.pixels[i]));
  return e;
}

double maxValue(const Image& a) { return double(*std::max_element(a.pixels.begin(), a.pixels.end())); }

}  // namespace

TEST_CASE("DRR 1e5 mm from the origin matches the CPU reference and the image at the origin", "[gpu][stress][far]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  auto drr = render::DrrRenderer::create(ctx);
  REQUIRE(drr.ok());
  const auto att = AttenuationMap::fromHounsfield();
  Image images[2];
  for (int far = 0; far < 2; ++far) {
    const Vec3 offset = far ? kFar : Vec3(0.0);
    const Volume v = test::obliqueShellVolume(offset);
    auto tex = vk::uploadVolume(ctx, v);
    REQUIRE(tex.ok());
    const PerspectiveProjection p = frontalProjection(offset, 0.5);
    const Image cpu = referenceLineIntegrals(v, p, att);
    images[far] = drr->lineIntegrals(*tex, v.voxelFromWorld(), p, att).value();
    const double error = maxAbs(cpu, images[far]), peak = maxValue(cpu);
    INFO((far ? "far" : "origin") << ": max error " << error << " of " << peak);
    CHECK(peak > 0.5);
    CHECK(error <= 5e-3 * peak);  // the bound of test_drr.cpp at the origin
    WARN("DRR " << (far ? "at 1e5 mm" : "at the origin") << ": max error vs double " << error / peak << " of the peak");
  }
  const double shiftError = maxAbs(images[0], images[1]);
  INFO("origin vs 1e5 mm: " << shiftError);
  CHECK(shiftError <= 5e-3 * maxValue(images[0]));
  WARN("DRR origin vs 1e5 mm: max difference " << shiftError / maxValue(images[0]) << " of the peak");
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("MIP 1e5 mm from the origin matches the CPU reference", "[gpu][stress][far]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  auto renderer = render::ProjectionRenderer::create(ctx);
  REQUIRE(renderer.ok());
  const Volume v = test::obliqueShellVolume(kFar);
  auto tex = vk::uploadVolume(ctx, v);
  REQUIRE(tex.ok());
  const ValueRange range = v.valueRange();
  for (const Vec3& dir : {Vec3(0, 1, 0), Vec3(0.3, -0.8, 0.52)}) {
    auto setup = makeParallelProjection(v, dir, {0, 0, 1}, 64, 48, 0.6);
    REQUIRE(setup.ok());
    const Image cpu = referenceProjection(v, *setup, ProjectionMode::Maximum);
    const Image gpuImage = renderer->render(*tex, *setup, ProjectionMode::Maximum).value();
    const double error = maxAbs(cpu, gpuImage);
    INFO("direction " << dir.x << "," << dir.y << "," << dir.z << ": max error " << error);
    CHECK(error <= 1e-3 * (range.max - range.min));  // the bound of test_projection.cpp
    WARN("MIP at 1e5 mm: max error vs double " << error / (range.max - range.min) << " of the range");
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("The fused view of a scene moved 1e5 mm equals the original", "[gpu][stress][far][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  FluoroBlendSettings blend;
  for (auto& r : blend.regions) r = {1.0, 0.0, false};  // the layer image alone
  std::vector<float> layers[2];
  std::vector<uint8_t> stencils[2];
  for (int far = 0; far < 2; ++far) {
    const Vec3 offset = far ? kFar : Vec3(0.0);
    geometry::CarmPose pose;
    pose.primaryDeg = 35.0;
    pose.secondaryDeg = -15.0;
    pose.detectorWidthPx = pose.detectorHeightPx = 96;
    pose.pixelPitchMm = {1.5, 1.5};
    pose.isocenterMm = offset;
    const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose).value();
    auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
    const Mesh mesh = test::sphereMesh(offset + Vec3(0, 0, 40), 6);  // outside the ball: S1 stays
    const Volume tissue = test::tissueBall(offset);
    REQUIRE(renderer->setMesh(&mesh).ok());
    render::SoftTissueLayer layer;
    layer.volume = &tissue;
    layer.slab = {offset, {0, 1, 0}, 30.0};
    layer.transferFunction = render::TransferFunction::create({{-1000, {0, 0, 0}, 0.0},
                                                               {0, {0, 0, 0}, 0.0},
                                                               {40, {0.2, 0.6, 1.0}, 0.02},
                                                               {80, {1.0, 0.9, 0.2}, 0.15}})
                                 .value();
    REQUIRE(renderer->setSoftTissue(&layer).ok());
    const Image frame(g.widthPx, g.heightPx);
    REQUIRE(renderer->render(g, &frame, blend, true).ok());
    layers[far] = renderer->readLayer().value().pixels;
    stencils[far] = renderer->readStencil().value();
  }
  size_t labelMismatch = 0, slabPixels = 0, vesselPixels = 0;
  double maxDifference = 0.0, sumDifference = 0.0;
  for (size_t i = 0; i < stencils[0].size(); ++i) {
    labelMismatch += stencils[0][i] != stencils[1][i];
    slabPixels += stencils[0][i] == uint8_t(FusionRegion::Slab);
    vesselPixels += stencils[0][i] == uint8_t(FusionRegion::Vessel);
    for (int c = 0; c < 4; ++c) {
      const double d = std::abs(layers[0][i * 4 + c] - layers[1][i * 4 + c]);
      sumDifference += d;
      if (stencils[0][i] == stencils[1][i]) maxDifference = std::max(maxDifference, d);
    }
  }
  const double meanDifference = sumDifference / double(layers[0].size());
  INFO("max layer difference " << maxDifference << " (pixels of equal label), mean " << meanDifference << ", label mismatches " << labelMismatch << " of " << stencils[0].size());
  CHECK(slabPixels > 500);
  CHECK(vesselPixels > 100);
  // Positions 1e5 mm out carry 0.008 mm of float rounding, which moves sample positions by that
  // much: a few edge pixels may flip label, single pixels change by a few hundredths (measured
  // 0.022 at most), the image as a whole does not (mean 7e-5).
  CHECK(labelMismatch <= stencils[0].size() / 200);
  CHECK(maxDifference <= 0.03);
  CHECK(meanDifference <= 1e-3);
  WARN("fused view at 1e5 mm: max difference " << maxDifference << ", mean " << meanDifference << ", " << labelMismatch
       << " label flips of " << stencils[0].size());
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU mutual information 1e5 mm from the origin equals the CPU reference", "[gpu][stress][far][registration]") {
  AF_REQUIRE_GPU();
  using namespace af::registration;
  Volume fixed = test::obliqueShellVolume(kFar);
  Volume moving = test::obliqueShellVolume(kFar);
  // The moving grid turned by 3 degrees about the volume centre, so the samples fall between voxels.
  const Vec3 c = fixed.centerWorld();
  moving.setWorldFromVoxel(glm::translate(Mat4(1.0), c) * rigidFromRotationVector({0.0, 0.05, 0.0}, {0.7, -0.4, 0.3}) *
                           glm::translate(Mat4(1.0), -c) * moving.worldFromVoxel());
  HistogramSpec spec;
  spec.bins = 32;
  spec.fixedRange = fixed.valueRange();
  spec.movingRange = moving.valueRange();
  auto level = makeMetricLevel(fixed, moving, spec, 0, 7);
  REQUIRE(level.ok());
  CpuMetricEvaluator cpu(*level);
  auto gpuEval = GpuMetricEvaluator::create(test::gpu(), *level);
  REQUIRE(gpuEval.ok());
  for (const Mat4& t : {Mat4(1.0), glm::translate(Mat4(1.0), c) * rigidFromRotationVector({0.02, 0.0, -0.03}, {1.5, 0.0, -0.8}) *
                                       glm::translate(Mat4(1.0), -c)}) {
    const auto vc = cpu.evaluate(t, MetricKind::MutualInformation);
    const auto vg = (*gpuEval)->evaluate(t, MetricKind::MutualInformation);
    REQUIRE(vc.ok());
    REQUIRE(vg.ok());
    INFO("CPU " << vc->value << " GPU " << vg->value);
    CHECK(std::abs(vg->value - vc->value) <= 1e-5 * std::abs(vc->value));  // the bound at the origin
    WARN("MI at 1e5 mm: GPU vs double relative difference " << std::abs(vg->value - vc->value) / std::abs(vc->value));
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

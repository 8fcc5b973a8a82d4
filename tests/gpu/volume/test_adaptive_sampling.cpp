// Adaptive sampling (seed 002): the spacing grows with the distance from the eye and each
// sample's opacity is corrected for its own thickness. Proven three ways on an endoscopic view
// from inside a vessel of the synthetic volume: the GPU follows the CPU reference sample for
// sample on the same adaptive lattice; the adaptive image stays within tolerance of uniform
// fine sampling; and without the correction it does not (both asserted), for ray casting and
// for texture slicing.
#include <catch2/catch.hpp>

#include <cmath>

#include "gpu/gpu_fixture.h"
#include "gpu/volume/volume_test_data.h"
#include "render/reference/reference_ray_caster.h"
#include "render/volume/volume_renderer.h"

using namespace af;

namespace {

struct Difference {
  double max = 0.0, mean = 0.0;
};

Difference rgbDifference(const Image& a, const Image& b) {
  Difference d;
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double e = std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c)));
        d.max = std::max(d.max, e);
        sum += e;
      }
  d.mean = sum / (3.0 * a.width * a.height);
  return d;
}

const Volume& vessels() {
  static const Volume v = test::makeVesselVolume(48);
  return v;
}

render::VolumeRenderSettings adaptiveSettings(bool correction) {
  render::VolumeRenderSettings s = test::angioscopySettings();
  s.stepMm = 0.1;
  s.adaptive.enabled = true;
  s.adaptive.fullResolutionMm = 2.0;
  s.adaptive.maxStepMm = 0.8;
  s.adaptive.opacityCorrection = correction;
  return s;
}

}  // namespace

TEST_CASE("adaptive ray casting follows the reference on the same lattice", "[volume][adaptive]") {
  auto camera = test::angioscopyCamera(vessels(), 48, 48);
  auto renderer = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(renderer->setVolume(vessels()).ok());
  for (const bool skipping : {true, false}) {
    render::VolumeRenderSettings s = adaptiveSettings(true);
    s.emptySpaceSkipping = skipping;
    auto gpu = renderer->renderImage(*camera, s, 48, 48);
    REQUIRE(gpu.ok());
    render::reference::ReferenceStats stats;
    auto cpu = render::reference::referenceVolumeRender(vessels(), *camera, s, 48, 48, {}, &stats);
    REQUIRE(cpu.ok());
    const Difference d = rgbDifference(gpu->rgba, *cpu);
    INFO("skipping " << skipping << ": max " << d.max << " mean " << d.mean);
    // The bounds of test_raycaster_vs_reference (table, filter, float).
    CHECK(d.max < 1e-2);
    CHECK(d.mean < 1e-3);
    // Fewer samples than the uniform lattice at the fine step takes.
    render::VolumeRenderSettings uniform = s;
    uniform.adaptive.enabled = false;
    render::reference::ReferenceStats uniformStats;
    REQUIRE(render::reference::referenceVolumeRender(vessels(), *camera, uniform, 48, 48, {}, &uniformStats).ok());
    INFO("samples adaptive " << stats.samples << " uniform " << uniformStats.samples);
    CHECK(double(stats.samples) < 0.75 * double(uniformStats.samples));
  }
}

TEST_CASE("adaptive sampling with opacity correction stays near fine uniform sampling, without it does not",
          "[volume][adaptive]") {
  auto camera = test::angioscopyCamera(vessels(), 64, 64);
  auto renderer = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(renderer->setVolume(vessels()).ok());
  for (const auto method : {render::RenderMethod::RayCast, render::RenderMethod::Slicing}) {
    render::VolumeRenderSettings fine = adaptiveSettings(true);
    fine.method = method;
    fine.adaptive.enabled = false;
    const Image truth = renderer->renderImage(*camera, fine, 64, 64).value().rgba;
    render::VolumeRenderSettings corrected = adaptiveSettings(true), uncorrected = adaptiveSettings(false);
    corrected.method = uncorrected.method = method;
    const Difference good = rgbDifference(renderer->renderImage(*camera, corrected, 64, 64).value().rgba, truth);
    const Difference bad = rgbDifference(renderer->renderImage(*camera, uncorrected, 64, 64).value().rgba, truth);
    INFO("method " << int(method) << ": corrected max " << good.max << " mean " << good.mean << "; uncorrected max "
                   << bad.max << " mean " << bad.mean);
    // The tolerance: mean 2e-3, largest 0.06 of the colour range. Without the correction the
    // image breaks the largest bound and is ten times further off on average.
    CHECK(good.mean < 2e-3);
    CHECK(good.max < 0.06);
    CHECK(bad.max > 0.06);
    CHECK(bad.mean > 10.0 * good.mean);
  }
}

TEST_CASE("adaptive sampling is refused where it has no meaning", "[volume][adaptive]") {
  auto renderer = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(renderer->setVolume(vessels()).ok());
  render::VolumeRenderSettings s = adaptiveSettings(true);
  auto ortho = test::orbitCamera(vessels(), 0.0, 0.0, 16, 16, true);
  auto r = renderer->renderImage(*ortho, s, 16, 16);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error().message, Catch::Contains("perspective"));
  s.classification = render::Classification::Preintegrated;
  CHECK_FALSE(render::validateRenderSettings(s).ok());
  s.classification = render::Classification::Post;
  s.mode = render::CompositeMode::XraySum;
  CHECK_FALSE(render::validateRenderSettings(s).ok());
  s.mode = render::CompositeMode::Dvr;
  s.adaptive.maxStepMm = 0.05;  // below the step
  CHECK_FALSE(render::validateRenderSettings(s).ok());
}

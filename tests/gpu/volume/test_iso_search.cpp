// The iso-surface search between samples (render_settings.h, isoRefineStepMm): its bounds on the
// GPU against their CPU reference, a closed form (a sheet thinner than the step, found where
// the plain lattice steps over it, at the exact crossing), the GPU's pruned search against the
// reference's full one, pruning on and off alike, and against the fine-step ground truth.
#include <catch2/catch.hpp>

#include <cmath>

#include "gpu/gpu_fixture.h"
#include "gpu/volume/volume_test_data.h"
#include "render/reference/reference_ray_caster.h"
#include "render/volume/empty_space_grid.h"
#include "render/volume/volume_renderer.h"

using namespace af;
using render::CompositeMode;
using render::Interpolation;

namespace {

const Volume& vessels() {
  static const Volume v = test::makeVesselVolume(40);
  return v;
}

int hits(const Image& rgba) {
  int n = 0;
  for (int y = 0; y < rgba.height; ++y)
    for (int x = 0; x < rgba.width; ++x) n += rgba.at(x, y, 3) > 0.5f;
  return n;
}

struct Agreement {
  int hits = 0, disagree = 0;  // hits of b; pixels hit in one image only
  double worst = 0.0;          // the largest colour difference where both hit
};

Agreement agreement(const Image& a, const Image& b) {
  Agreement r;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const bool ha = a.at(x, y, 3) > 0.5f, hb = b.at(x, y, 3) > 0.5f;
      r.hits += hb;
      r.disagree += ha != hb;
      if (ha && hb)
        for (int c = 0; c < 3; ++c) r.worst = std::max(r.worst, std::abs(double(a.at(x, y, c)) - b.at(x, y, c)));
    }
  return r;
}

render::VolumeRenderSettings vesselIsoSettings(double stepMm, double refineMm) {
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  s.mode = CompositeMode::Iso;
  s.isoValue = 300.0;  // three quarters of the lumen's contrast: a narrower surface
  s.stepMm = stepMm;
  s.isoRefineStepMm = refineMm;
  return s;
}

}  // namespace

TEST_CASE("the iso search's bounds on the GPU equal their CPU reference, for either sign of the rescale",
          "[gpu][volume][iso]") {
  AF_REQUIRE_GPU();
  // The same stored voxels with the rescale's slope negated: the smallest texel is the largest value.
  Volume flipped = Volume::create(vessels().dims(), VoxelType::Int16, vessels().worldFromVoxel(), -0.5, 300.0).value();
  for (int64_t i = 0; i < flipped.voxelCount(); ++i) flipped.setStored(i, vessels().storedAt(i));
  for (const Volume* volume : {&vessels(), static_cast<const Volume*>(&flipped)}) {
    auto rc = render::VolumeRenderer::create(test::gpu()).value();
    REQUIRE(rc->setVolume(*volume).ok());
    auto camera = test::orbitCamera(*volume, 20, 10, 16, 16);
    REQUIRE(rc->renderImage(*camera, vesselIsoSettings(1.0, 0.1), 16, 16).ok());
    REQUIRE(rc->grid().hasSurfaceBound());
    const std::vector<render::SurfaceBoundRecord> gpu = rc->grid().readSurfaceBound();
    const std::vector<render::SurfaceBoundRecord> cpu = render::referenceSurfaceBound(*volume);
    REQUIRE(gpu.size() == cpu.size());
    REQUIRE(rc->grid().blockCount() == render::blockCountFor(volume->dims()));
    double worstValue = 0.0, worstSlope = 0.0, largestSlope = 0.0;
    for (size_t i = 0; i < gpu.size(); ++i) {
      worstValue = std::max(worstValue, double(std::abs(gpu[i].maxValue - cpu[i].maxValue)));
      worstSlope = std::max(worstSlope, double(std::abs(gpu[i].slope - cpu[i].slope)));
      largestSlope = std::max(largestSlope, double(cpu[i].slope));
    }
    INFO("rescale slope " << volume->rescaleSlope() << ": worst value difference " << worstValue << ", slope "
                          << worstSlope << " (largest slope " << largestSlope << ")");
    // 16-bit texels, exact in float; the rescale in float: 1e-5 of the 400 range.
    CHECK(worstValue <= 4e-3);
    CHECK(worstSlope <= 4e-3);
    CHECK(largestSlope > 50.0);  // the walls are steep: a bound of 0 would pass nothing
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the iso search finds a sheet thinner than the step at its exact crossing, where the lattice steps over it",
          "[gpu][volume][iso]") {
  AF_REQUIRE_GPU();
  // Voxels 1 mm, axis-aligned from the world origin; value 100 on the plane x = 12, 0 elsewhere:
  // along x the trilinear field is the tent 100 (1 - |x - 12|), at or above 60 only on
  // [11.6, 12.4]. Parallel rays along +x from x = -8 at a 3 mm step sample x = 1, 4, .., 10, 13:
  // all below 60, so the plain lattice misses the sheet. The search must hit it at x = 11.6,
  // which depth shading over x in [10, 14] turns into the colour: the headlight is along the
  // normal, so rgb = (1 - 0.4) (surface (ambient + diffuse) + specular).
  Volume sheet = Volume::create({24, 24, 24}, VoxelType::Float32, Volume::axisAlignedWorldFromVoxel({1, 1, 1}, {0, 0, 0})).value();
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 24; ++j) sheet.data<float>()[sheet.index(12, j, k)] = 100.0f;
  auto rc = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(rc->setVolume(sheet).ok());
  geometry::OrthographicParams o;
  o.centerMm = {12.0, 11.5, 11.5};
  o.direction = {1.0, 0.0, 0.0};
  o.pixelMm = 1.0;
  o.width = o.height = 16;
  o.backMm = 20.0;
  const auto camera = geometry::OrthographicCamera::create(o).value();
  render::VolumeRenderSettings s;
  s.mode = CompositeMode::Iso;
  s.isoValue = 60.0;
  s.stepMm = 3.0;
  s.surfaceRgb = {0.5, 0.5, 0.5};
  s.depthShading = 1.0;
  s.depthNearMm = 18.0;  // x = 10
  s.depthFarMm = 22.0;   // x = 14
  const render::ShadingParams sh;
  const double expected = (1.0 - 0.4) * (0.5 * (sh.ambient + sh.diffuse) + sh.specular);

  const Image plain = rc->renderImage(camera, s, 16, 16).value().rgba;
  CHECK(hits(plain) == 0);
  s.isoRefineStepMm = 0.05;
  const auto searched = rc->renderImage(camera, s, 16, 16).value();
  REQUIRE(hits(searched.rgba) == 16 * 16);
  double worst = 0.0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(searched.rgba.at(x, y, c) - expected));
  INFO("worst colour difference " << worst << " (0.01 is 0.067 mm of depth); samples " << searched.stats.samplesTaken);
  // The sampler's 8-bit weights move the crossing by up to 100 / 512 / 100 = 0.002 mm.
  CHECK(worst <= 0.01);

  // The reference's full search and the GPU's pruned one give the same image; without skipping
  // the GPU searches everything too, taking more samples for the same image.
  auto cpu = render::reference::referenceVolumeRender(sheet, camera, s, 16, 16);
  REQUIRE(cpu.ok());
  CHECK(test::maxAbsDifference(searched.rgba, *cpu) <= 0.01);
  render::VolumeRenderSettings full = s;
  full.emptySpaceSkipping = false;
  const auto unpruned = rc->renderImage(camera, full, 16, 16).value();
  CHECK(test::maxAbsDifference(searched.rgba, unpruned.rgba) <= 1e-4);
  CHECK(unpruned.stats.samplesTaken > searched.stats.samplesTaken);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the GPU's pruned iso search matches the reference's full search and comes close to the fine-step truth",
          "[gpu][volume][iso][reference]") {
  AF_REQUIRE_GPU();
  auto rc = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(rc->setVolume(vessels()).ok());
  const int w = 96, h = 80;
  for (bool ortho : {false, true}) {
    auto camera = test::orbitCamera(vessels(), -50, 20, w, h, ortho);
    // A 3 mm step: about three voxels, so the thin curved tube (0.04 of the grid: 1.6 voxels
    // in radius, narrower at the iso value) falls between samples on many rays.
    render::VolumeRenderSettings s = vesselIsoSettings(3.0, 0.02);
    render::setDepthRangeFromVolume(vessels(), *camera, s);
    const auto gpu = rc->renderImage(*camera, s, w, h).value();
    render::reference::ReferenceOptions gpuMethod;
    gpuMethod.convergedIso = false;  // the GPU's 6 bisections
    const Image cpu = render::reference::referenceVolumeRender(vessels(), *camera, s, w, h, gpuMethod).value();
    const Agreement same = agreement(gpu.rgba, cpu);
    INFO((ortho ? "orthographic" : "perspective") << ": against the reference's search: hits " << same.hits
                                                  << ", disagreeing " << same.disagree << ", worst colour " << same.worst);
    // As the plain iso test: grazing rays may flip with the sampler's value error.
    CHECK(same.hits > 150);
    CHECK(same.disagree <= 3);
    CHECK(same.worst <= 0.03);

    // The truth: the plain lattice at 0.02 mm, converged. The search down to the same 0.02 mm
    // at a 3 mm step must come far closer to it than the plain 3 mm lattice (a ray grazing a
    // tube crosses the surface on a chord that may be shorter than either resolves).
    render::VolumeRenderSettings fine = s;
    fine.stepMm = 0.02;
    fine.isoRefineStepMm = 0.0;
    const Image truth = render::reference::referenceVolumeRender(vessels(), *camera, fine, w, h).value();
    render::VolumeRenderSettings plain = s;
    plain.isoRefineStepMm = 0.0;
    const auto coarse = rc->renderImage(*camera, plain, w, h).value();
    const Agreement searched = agreement(gpu.rgba, truth), stepped = agreement(coarse.rgba, truth);
    INFO("against the 0.02 mm truth: searched " << searched.disagree << " pixels differ (samples "
                                                << gpu.stats.samplesTaken << "), plain 3 mm " << stepped.disagree
                                                << " (samples " << coarse.stats.samplesTaken << ")");
    CHECK(stepped.disagree >= 30);  // the case is one the search must fix
    CHECK(searched.disagree <= 3);
    CHECK(gpu.stats.samplesTaken < 4 * coarse.stats.samplesTaken);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the iso search is the same with its pruning on and off, for every interpolation",
          "[gpu][volume][iso]") {
  AF_REQUIRE_GPU();
  auto rc = render::VolumeRenderer::create(test::gpu()).value();
  REQUIRE(rc->setVolume(vessels()).ok());
  auto camera = test::orbitCamera(vessels(), 30, 20, 80, 64);
  for (Interpolation interpolation : {Interpolation::Linear, Interpolation::Nearest, Interpolation::Cubic}) {
    render::VolumeRenderSettings s = vesselIsoSettings(1.5, 0.1);
    s.interpolation = interpolation;
    const auto on = rc->renderImage(*camera, s, 80, 64).value();
    s.emptySpaceSkipping = false;
    const auto off = rc->renderImage(*camera, s, 80, 64).value();
    const Agreement a = agreement(on.rgba, off.rgba);
    INFO(render::interpolationName(interpolation) << ": hits " << a.hits << ", disagreeing " << a.disagree << ", worst "
                                                  << a.worst << "; samples " << on.stats.samplesTaken << " with pruning, "
                                                  << off.stats.samplesTaken << " without");
    CHECK(a.hits > 50);
    CHECK(a.disagree == 0);
    // The sample before a skipped brick is re-evaluated at a position rounded differently.
    CHECK(a.worst <= 1e-3);
    CHECK(on.stats.samplesTaken < off.stats.samplesTaken);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

// The GPU ray caster against itself: what may only save work (empty-space and result-bound
// skipping, early termination, rendering a tile) changes the image by no more than its stated
// bound, the GPU-built empty-space grid equals its CPU twin, and bad input is refused.
#include <catch2/catch.hpp>

#include <cmath>

#include "gpu/gpu_fixture.h"
#include "gpu/volume/volume_test_data.h"
#include "render/volume/transfer_tables.h"
#include "render/volume/volume_renderer.h"

using namespace af;
using render::Classification;
using render::CompositeMode;

namespace {

// One ray caster per test case (it must not outlive the test binary's context).
std::unique_ptr<render::VolumeRenderer> raycasterFor(const Volume& volume) {
  auto r = render::VolumeRenderer::create(test::gpu());
  REQUIRE(r.ok());
  REQUIRE((*r)->setVolume(volume).ok());
  return std::move(r).value();
}

const Volume& vessels() {
  static const Volume v = test::makeVesselVolume();
  return v;
}

// The same view rendered with skipping on and off.
std::pair<render::VolumeFrame, render::VolumeFrame> withAndWithoutSkipping(render::VolumeRenderer& rc,
                                                                           const geometry::Camera& camera,
                                                                           render::VolumeRenderSettings s) {
  s.emptySpaceSkipping = true;
  auto on = rc.renderImage(camera, s, camera.width(), camera.height());
  s.emptySpaceSkipping = false;
  auto off = rc.renderImage(camera, s, camera.width(), camera.height());
  REQUIRE(on.ok());
  REQUIRE(off.ok());
  return {std::move(on).value(), std::move(off).value()};
}

}  // namespace

TEST_CASE("the empty-space grid built on the GPU equals the CPU's brick ranges", "[gpu][volume]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  auto camera = test::orbitCamera(vessels(), 0, 0, 16, 16);
  REQUIRE(rcOwner->renderImage(*camera, test::vesselDvrSettings(), 16, 16).ok());
  const auto gpu = rcOwner->grid().read();
  const auto cpu = render::referenceBrickRanges(vessels());
  REQUIRE(gpu.size() == cpu.size());
  int visible = 0;
  for (size_t i = 0; i < gpu.size(); ++i) {
    // Exact: the same stored voxels through the same affine rescale, in float.
    CHECK(gpu[i].minValue == Approx(cpu[i].minValue).margin(1e-3));
    CHECK(gpu[i].maxValue == Approx(cpu[i].maxValue).margin(1e-3));
    visible += gpu[i].visible > 0.5f;
  }
  // The transfer function is transparent below 120: most bricks are invisible, some not.
  CHECK(visible > 0);
  CHECK(visible < int(gpu.size()) / 2);
  // Visibility: the CPU's prefix test on the CPU's ranges; distances: a brute-force Chebyshev
  // distance from the GPU's flags (both exact: integers and the same float ranges).
  const render::VolumeRenderSettings s = test::vesselDvrSettings();
  const auto table = render::transferTable(s.transferFunction, AF_TF_TABLE_SIZE);
  const auto prefix = render::visibilityPrefix(table);
  const double lo = s.transferFunction.valueMin(), range = s.transferFunction.valueMax() - lo;
  const auto distances = render::referenceBrickDistances(gpu, rcOwner->grid().brickCount());
  int mismatched = 0, far = 0;
  for (size_t i = 0; i < gpu.size(); ++i) {
    const bool expected = render::anyVisible(prefix, (cpu[i].minValue - lo) / range, (cpu[i].maxValue - lo) / range);
    mismatched += expected != (gpu[i].visible > 0.5f);
    CHECK(gpu[i].distance == distances[i]);
    far += distances[i] > 2.0f;
  }
  CHECK(mismatched == 0);
  CHECK(far > 0);  // some jumps cross more than one brick
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("skipping empty space and bounded bricks changes no pixel beyond float rounding", "[gpu][volume]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  struct Case {
    CompositeMode mode;
    Classification classification;
    double tolerance;   // see below
    double mustSkip;    // least fraction of the samples skipped
  };
  // Skipped samples contribute exactly nothing (alpha 0, a value that cannot win the maximum,
  // a brick below the iso value), so those images are identical; iso re-evaluates the sample
  // before a skipped brick at a position rounded differently (1e-4 of the value range moves the
  // secant by far less); the X-ray sums add constant bricks as count x value, a different
  // summation order (float, 1e-5 relative of sums of a few hundred samples).
  // MIP and CVP can only skip bricks behind a brighter sample, so less.
  const Case cases[] = {{CompositeMode::Dvr, Classification::Post, 1e-6, 0.25},
                        {CompositeMode::Dvr, Classification::Pre, 1e-6, 0.25},
                        {CompositeMode::Dvr, Classification::Preintegrated, 1e-6, 0.25},
                        {CompositeMode::Mip, Classification::Post, 1e-6, 0.03},
                        {CompositeMode::MinIp, Classification::Post, 1e-6, 0.0},
                        {CompositeMode::Cvp, Classification::Post, 1e-6, 0.03},
                        {CompositeMode::Iso, Classification::Post, 1e-3, 0.25},
                        {CompositeMode::XrayAverage, Classification::Post, 1e-3, 0.0},
                        {CompositeMode::XraySum, Classification::Post, 1e-4, 0.0}};
  for (bool ortho : {false, true})
    for (const Case& c : cases) {
      render::VolumeRenderSettings s = test::vesselDvrSettings();
      s.mode = c.mode;
      s.classification = c.classification;
      s.shading = c.mode == CompositeMode::Dvr;
      auto camera = test::orbitCamera(vessels(), 30, 20, 48, 40, ortho);
      const auto [on, off] = withAndWithoutSkipping(*rcOwner, *camera, s);
      const double error = test::maxAbsDifference(on.rgba, off.rgba);
      INFO("mode " << render::compositeModeName(c.mode) << " " << render::classificationName(c.classification)
                   << (ortho ? " orthographic" : " perspective") << ": max difference " << error << ", skipped "
                   << on.stats.samplesSkipped << " of " << off.stats.samplesTaken);
      CHECK(error <= c.tolerance * (c.mode == CompositeMode::XrayAverage ? 400.0 : 1.0));
      CHECK(off.stats.samplesSkipped == 0);
      CHECK(on.stats.samplesTaken + on.stats.samplesSkipped >= off.stats.samplesTaken / 2);
      if (c.mustSkip > 0.0) CHECK(double(on.stats.samplesSkipped) > c.mustSkip * double(off.stats.samplesTaken));
    }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("skipping keeps every brick a 2-D widget can reach, also where the 1-D function is transparent",
          "[gpu][volume][widgets]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  for (bool oneD : {true, false}) {
    render::VolumeRenderSettings s = test::vesselDvrSettings();
    s.widgets = test::vesselWidgets();
    // Without the 1-D function every visible brick is one the widgets mark.
    if (!oneD) s.transferFunction = test::transparentTf(0.0, 400.0);
    auto camera = test::orbitCamera(vessels(), 30, 20, 48, 40);
    const auto [on, off] = withAndWithoutSkipping(*rcOwner, *camera, s);
    const double opacity = test::meanAlpha(off.rgba);
    INFO((oneD ? "with" : "without") << " the 1-D function: max difference " << test::maxAbsDifference(on.rgba, off.rgba)
                                     << ", skipped " << on.stats.samplesSkipped << " of " << off.stats.samplesTaken
                                     << ", mean opacity " << opacity);
    CHECK(opacity > 0.01);  // the vessels cover a few per cent of the view
    CHECK(test::maxAbsDifference(on.rgba, off.rgba) <= 1e-6);
    CHECK(double(on.stats.samplesSkipped) > 0.25 * double(off.stats.samplesTaken));
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the adaptive result bound measures a frame with and one without it, holds the faster, and changes no pixel",
          "[gpu][volume]") {
  AF_REQUIRE_GPU();
  for (CompositeMode mode : {CompositeMode::Mip, CompositeMode::MinIp, CompositeMode::Cvp}) {
    auto rcOwner = raycasterFor(vessels());  // fresh: nothing measured yet
    render::VolumeRenderSettings s = test::vesselDvrSettings();
    s.mode = mode;
    s.adaptiveResultBound = true;
    auto camera = test::orbitCamera(vessels(), 30, 20, 48, 40);
    auto with = rcOwner->renderImage(*camera, s, 48, 40);
    auto without = rcOwner->renderImage(*camera, s, 48, 40);
    REQUIRE(with.ok());
    REQUIRE(without.ok());
    INFO(render::compositeModeName(mode) << ": with the bound " << with->stats.gpuMs << " ms, " << with->stats.samplesSkipped
                                         << " samples skipped; without " << without->stats.gpuMs << " ms");
    CHECK_FALSE(with->stats.resultBoundPaused);
    CHECK(without->stats.resultBoundPaused);
    CHECK(without->stats.samplesSkipped == 0);
    CHECK(test::maxAbsDifference(with->rgba, without->rgba) <= 1e-6);
    const bool keep = with->stats.gpuMs < render::kResultBoundKeepRatio * without->stats.gpuMs;
    for (int f = 0; f < render::kResultBoundHoldFrames; ++f) {
      auto frame = rcOwner->renderImage(*camera, s, 48, 40);
      REQUIRE(frame.ok());
      CHECK(frame->stats.resultBoundPaused == !keep);
      CHECK(frame->stats.samplesSkipped == (keep ? with->stats.samplesSkipped : 0u));
    }
    auto again = rcOwner->renderImage(*camera, s, 48, 40);
    REQUIRE(again.ok());
    CHECK_FALSE(again->stats.resultBoundPaused);  // measured again
    CHECK(again->stats.samplesSkipped == with->stats.samplesSkipped);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("early ray termination changes a pixel by at most the transmittance it stops at", "[gpu][volume]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  auto camera = test::orbitCamera(vessels(), -40, 10, 40, 40);
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  s.transferFunction = render::TransferFunction::create({{0.0, {0.2, 0.2, 0.2}, 0.05}, {400.0, {1.0, 0.9, 0.8}, 3.0}}).value();
  s.earlyTerminationTransmittance = 0.0;
  auto full = rcOwner->renderImage(*camera, s, 40, 40);
  s.earlyTerminationTransmittance = 1.0 / 256.0;
  auto cut = rcOwner->renderImage(*camera, s, 40, 40);
  REQUIRE(full.ok());
  REQUIRE(cut.ok());
  // What is left behind a ray stopped at T < eps adds at most T * max(rgb) <= eps per channel.
  CHECK(test::maxAbsDifference(full->rgba, cut->rgba) <= 1.0 / 256.0 + 1e-6);
  CHECK(cut->stats.samplesTaken < full->stats.samplesTaken);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("opacity composes to the same total over a path at any step", "[gpu][volume]") {
  AF_REQUIRE_GPU();
  // A constant medium, rays along +y through an orthographic camera, and two clip planes that
  // leave a path of exactly L = 8 mm between lattice points for steps 0.5, 0.125 and 0.03125
  // mm: 16, 64 and 256 samples, each alpha = 1 - exp(-tau h), total 1 - exp(-tau L).
  Volume v = Volume::create({16, 40, 16}, VoxelType::Float32, Volume::axisAlignedWorldFromVoxel({1, 1, 1}, {-7.5, -19.5, -7.5})).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.data<float>()[i] = 100.0f;
  auto rcOwner = raycasterFor(v);
  geometry::OrthographicParams o;
  o.centerMm = {0.0, 0.0, 0.0};
  o.direction = {0.0, 1.0, 0.0};
  o.pixelMm = 1.0;
  o.width = o.height = 8;
  o.backMm = 100.0;  // rays start at y = -100: t = y + 100
  const auto camera = geometry::OrthographicCamera::create(o).value();
  for (double tau : {1e-4, 0.01, 0.3, 3.0}) {
    std::vector<double> totals;
    for (double h : {0.5, 0.125, 0.03125}) {
      render::VolumeRenderSettings s;
      s.transferFunction = render::TransferFunction::create({{0.0, {1, 1, 1}, tau}, {200.0, {1, 1, 1}, tau}}).value();
      s.stepMm = h;
      s.earlyTerminationTransmittance = 0.0;
      // y in [a, a + 8] with a = 0.01 (not a lattice point of any step): t in [100.01, 108.01].
      s.clipPlanes = {{{0.0, -1.0, 0.0}, -0.01}, {{0.0, 1.0, 0.0}, 8.01}};
      auto frame = rcOwner->renderImage(camera, s, 8, 8);
      REQUIRE(frame.ok());
      totals.push_back(frame->rgba.at(4, 4, 3));
    }
    const double exact = -std::expm1(-tau * 8.0);
    for (double t : totals) {
      INFO("tau " << tau << ": " << t << " vs exact " << exact);
      CHECK(std::abs(t - exact) <= 1e-4 * exact);
    }
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("a tile rendered at its own size holds the same pixels as the full view", "[gpu][volume]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  auto camera = test::orbitCamera(vessels(), 15, -10, 64, 48);
  const render::VolumeRenderSettings s = test::vesselDvrSettings();
  auto full = rcOwner->renderImage(*camera, s, 64, 48);
  REQUIRE(full.ok());
  auto tile = render::RenderTarget::create(test::gpu(), 24, 16).value();
  const geometry::PixelRegion region{20.0, 12.0, 24.0, 16.0};
  auto part = rcOwner->render(*camera, s, tile, true, &region);
  REQUIRE(part.ok());
  double error = 0.0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x)
      for (int c = 0; c < 4; ++c)
        error = std::max(error, std::abs(double(part->rgba.at(x, y, c)) - full->rgba.at(x + 20, y + 12, c)));
  // The same rays up to the float rounding of the resampled grid (a few ulp of direction).
  CHECK(error <= 2e-3);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("bad render input is refused with a message", "[gpu][volume]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  auto camera = test::orbitCamera(vessels(), 0, 0, 8, 8);
  auto expectRefused = [&](render::VolumeRenderSettings s, const std::string& fragment) {
    auto r = rcOwner->renderImage(*camera, s, 8, 8);
    REQUIRE_FALSE(r.ok());
    INFO(r.error().message);
    CHECK(r.error().message.find(fragment) != std::string::npos);
  };
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  s.stepMm = 0.0;
  expectRefused(s, "step");
  s = test::vesselDvrSettings();
  s.windowLow = std::nan("");
  expectRefused(s, "window");
  s = test::vesselDvrSettings();
  s.classification = Classification::Pre;
  s.interpolation = render::Interpolation::Cubic;
  expectRefused(s, "pre-classification");
  s = test::vesselDvrSettings();
  s.clipPlanes.assign(7, {{0.0, 0.0, 1.0}, 0.0});
  expectRefused(s, "clip planes");
  s = test::vesselDvrSettings();
  s.gradientOpacity = {{0.0, 0.0}, {10.0, 1.0}};
  s.classification = Classification::Preintegrated;
  expectRefused(s, "post-classification");
  s = test::vesselDvrSettings();
  s.widgets = test::vesselWidgets();
  s.classification = Classification::Pre;
  expectRefused(s, "post-classification");
  s = test::vesselDvrSettings();
  s.widgets = test::vesselWidgets();
  s.method = render::RenderMethod::Slicing;
  expectRefused(s, "slicing");
  CHECK_FALSE(render::TransferFunction::create({}).ok());
  CHECK_FALSE(render::TransferFunction::create({{10.0, {1, 1, 1}, 1.0}, {5.0, {1, 1, 1}, 1.0}}).ok());
  CHECK_FALSE(render::RenderTarget::create(test::gpu(), 0, 10).ok());
  CHECK_FALSE(render::RenderTarget::create(test::gpu(), 100000, 10).ok());
  geometry::PinholeParams p;
  p.eyeMm = {std::nan(""), 0.0, 0.0};
  CHECK_FALSE(geometry::PinholeCamera::create(p).ok());
  auto empty = render::VolumeRenderer::create(test::gpu()).value();
  auto noVolume = empty->renderImage(*camera, test::vesselDvrSettings(), 8, 8);
  REQUIRE_FALSE(noVolume.ok());
  CHECK(noVolume.error().message.find("needs a volume") != std::string::npos);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("texture slicing agrees with ray casting: exactly where they sample the same points", "[gpu][volume][slicing]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  for (Classification c : {Classification::Post, Classification::Preintegrated})
    for (bool ortho : {true, false}) {
      render::VolumeRenderSettings s = test::vesselDvrSettings();
      s.classification = c;
      s.earlyTerminationTransmittance = 0.0;
      auto camera = test::orbitCamera(vessels(), 25, 10, 40, 32, ortho);
      s.method = render::RenderMethod::RayCast;
      auto cast = rcOwner->renderImage(*camera, s, 40, 32);
      s.method = render::RenderMethod::Slicing;
      auto sliced = rcOwner->renderImage(*camera, s, 40, 32);
      REQUIRE(cast.ok());
      REQUIRE(sliced.ok());
      CHECK(sliced->stats.slicesDrawn > 10);
      double worst = 0.0, sum = 0.0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 40; ++x)
          for (int ch = 0; ch < 4; ++ch) {
            const double e = std::abs(double(cast->rgba.at(x, y, ch)) - sliced->rgba.at(x, y, ch));
            worst = std::max(worst, e);
            sum += e;
          }
      const double mean = sum / (40.0 * 32.0 * 4.0);
      INFO(render::classificationName(c) << (ortho ? " orthographic" : " perspective") << ": max " << worst << " mean " << mean);
      // Orthographic: slices at depths k h from the view point are the ray caster's lattice,
      // so only the rasteriser's sample position (the fragment's interpolated world point, float)
      // and the back-to-front blend order differ: 1e-3. Perspective: the slicer samples planes
      // where the rays sample spheres, up to h / 2 apart at the image corners (the lattice
      // positions of a vessel edge differ by up to half a step): 0.15 at a pixel on an edge,
      // 5e-3 on average. Pre-integrated, the slicer also composites the segment from the last
      // slice inside the grid to the next one (the texture clamps to the edge value), which the
      // ray caster's lattice does not hold: where a vessel is cut by the grid's face that adds
      // up to one segment's opacity at those pixels (measured 0.011 orthographic, 0.22
      // perspective, on a handful of pixels; means 6e-6 and 1.6e-4).
      const bool preint = c == Classification::Preintegrated;
      CHECK(worst <= (ortho ? (preint ? 0.03 : 1e-3) : (preint ? 0.3 : 0.15)));
      CHECK(mean <= (ortho ? 1e-4 : 5e-3));
    }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("one render target serves frames of any size", "[gpu][volume]") {
  AF_REQUIRE_GPU();
  auto rcOwner = raycasterFor(vessels());
  auto camera = test::orbitCamera(vessels(), 40, 0, 64, 48);
  const render::VolumeRenderSettings s = test::vesselDvrSettings();
  auto full = rcOwner->renderImage(*camera, s, 32, 24);
  REQUIRE(full.ok());
  auto target = render::RenderTarget::create(test::gpu(), 64, 48).value();
  REQUIRE(rcOwner->render(*camera, s, target).ok());
  // Resized between frames (a reduced-resolution frame while moving): the old image goes to the
  // frame's deletion queue and the same view renders at the new size.
  vk::FrameContext frame(test::gpu());
  REQUIRE(target.resize(frame, 32, 24).ok());
  CHECK(frame.retiredCount() == 2);
  CHECK(target.width() == 32);
  auto small = rcOwner->render(*camera, s, target);
  REQUIRE(small.ok());
  CHECK(test::maxAbsDifference(small->rgba, full->rgba) == 0.0);
  CHECK(target.resize(frame, 32, 24).ok());  // same size: nothing retired
  CHECK(frame.retiredCount() == 2);
  CHECK_FALSE(target.resize(frame, 0, 24).ok());
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("a ray of more loop passes than the device runs is refused, not composited short", "[gpu][volume][limit]") {
  AF_REQUIRE_GPU();
  // llvmpipe ends an invocation's loops after 65535 iterations in all: a ray across this 96^3
  // volume (about 90 mm in view) at 0.001 mm needs about 90000 passes without skipping. A real
  // GPU runs them all: then every sample is taken (10x those at 0.01 mm).
  const Volume big = test::makeVesselVolume(96);
  auto rcOwner = raycasterFor(big);
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  s.mode = CompositeMode::Mip;
  s.emptySpaceSkipping = false;
  auto camera = test::orbitCamera(big, 0, 0, 8, 8);
  s.stepMm = 0.01;
  auto coarse = rcOwner->renderImage(*camera, s, 8, 8);
  REQUIRE(coarse.ok());  // about 9000 passes a ray
  s.stepMm = 0.001;
  auto fine = rcOwner->renderImage(*camera, s, 8, 8);
  const bool lavapipe = test::gpu().deviceName().find("llvmpipe") != std::string::npos;
  INFO(test::gpu().deviceName() << ": " << (fine.ok() ? std::string("rendered") : fine.error().message));
  if (lavapipe) {
    REQUIRE_FALSE(fine.ok());
    CHECK(fine.error().message.find("cut short") != std::string::npos);
    CHECK(fine.error().message.find("use a step of at least") != std::string::npos);
  } else {
    REQUIRE(fine.ok());
    CHECK(double(fine->stats.samplesTaken) == Approx(10.0 * double(coarse->stats.samplesTaken)).epsilon(0.01));
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

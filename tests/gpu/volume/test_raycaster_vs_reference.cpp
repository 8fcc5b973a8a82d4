// The GPU ray caster against the CPU reference in double (render/reference): every mode,
// classification, interpolation and camera kind at the same step, with stated tolerances, and
// the closed forms the reference does not need (the shaded normal of a linear field).
//
// Where the GPU differs from exact arithmetic (the bounds the tolerances come from):
//  - a 16-bit texel filtered by the sampler: lavapipe's linear filter weights carry 8 bits of
//    sub-texel precision, so a trilinear value may be off by 1/512 of a neighbour difference
//    (the vessel volume's steepest neighbour difference is about 1/3 of its 400 range: 0.3);
//  - the transfer function through its 4096-entry table (exact at the entries, linear between:
//    the vessel function is linear between points, so only the entries bracketing a point
//    differ, by at most the slope change times 1/4 of an entry);
//  - float accumulation over at most a few hundred samples (1e-5 relative).
// A colour is a sum of T alpha rgb over samples; a value error dv changes alpha by
// h |dtau/dv| dv (<= 0.4 mm x 1.1/80 per unit x 0.3 = 1.7e-3 per sample at the steepest
// part of the function), and about 5 samples of a ray lie on that part at a vessel wall, so a
// pixel may differ by 1e-2; nearly all differ by far less, hence two bounds: the largest and
// the mean difference. These bounds hold for any Vulkan sampler; lavapipe's 16-bit path filters
// far more precisely (measured: DVR max 4e-5, pre-classified 3.5e-4, scalar modes 1.6e-5 of
// the range, iso colour 1.2e-5), so a regression shows long before a bound is reached only on
// real GPUs, and the measured figures are in docs/BENCHMARKS.md.
#include <catch2/catch.hpp>

#include <cmath>

#include "geometry/carm_geometry.h"
#include "gpu/gpu_fixture.h"
#include "gpu/volume/volume_test_data.h"
#include "render/reference/reference_ray_caster.h"
#include "render/volume/volume_renderer.h"

using namespace af;
using render::Classification;
using render::CompositeMode;
using render::Interpolation;

namespace {

struct Difference {
  double max = 0.0, mean = 0.0;
};

Difference compare(const Image& gpu, const Image& cpu, int firstChannel, int channels, double scale = 1.0) {
  Difference d;
  double sum = 0.0;
  size_t n = 0;
  for (int y = 0; y < gpu.height; ++y)
    for (int x = 0; x < gpu.width; ++x)
      for (int c = firstChannel; c < firstChannel + channels; ++c) {
        const double e = std::abs(double(gpu.at(x, y, c)) - cpu.at(x, y, c)) / scale;
        d.max = std::max(d.max, e);
        sum += e;
        ++n;
      }
  d.mean = sum / double(n);
  return d;
}

const Volume& vessels() {
  static const Volume v = test::makeVesselVolume(40);
  return v;
}

struct Fixture {
  std::unique_ptr<render::VolumeRenderer> raycaster;
  explicit Fixture(const Volume& volume) {
    raycaster = render::VolumeRenderer::create(test::gpu()).value();
    REQUIRE(raycaster->setVolume(volume).ok());
  }
  std::pair<Image, Image> both(const Volume& volume, const geometry::Camera& camera, const render::VolumeRenderSettings& s,
                               int w, int h, bool convergedIso = false) {
    auto gpu = raycaster->renderImage(camera, s, w, h);
    REQUIRE(gpu.ok());
    render::reference::ReferenceOptions options;
    options.convergedIso = convergedIso;
    auto cpu = render::reference::referenceVolumeRender(volume, camera, s, w, h, options);
    REQUIRE(cpu.ok());
    return {std::move(gpu->rgba), std::move(cpu).value()};
  }
};

}  // namespace

TEST_CASE("GPU DVR matches the reference for every classification, interpolation and camera", "[gpu][volume][reference]") {
  AF_REQUIRE_GPU();
  Fixture f(vessels());
  struct Case {
    Classification classification;
    Interpolation interpolation;
    bool shading, orthographic, sobel;
    double maxError, meanError;
  };
  // Pre-classification stores (tau rgb, tau) as 16-bit floats: 3 significant digits of each
  // sample's extinction (1e-3 relative) add about as much as the value error does. Cubic reads
  // 8 linear fetches, each with the sampler's error. Shading multiplies the colour by up to
  // ambient + diffuse + specular = 1.2 and adds the normal's error (gradients are differences
  // of filtered samples: 2 x 1/512 of a neighbour difference over a 2-voxel baseline).
  const Case cases[] = {
      {Classification::Post, Interpolation::Linear, false, false, false, 0.02, 1e-3},
      {Classification::Post, Interpolation::Linear, false, true, false, 0.02, 1e-3},
      {Classification::Post, Interpolation::Nearest, false, false, false, 0.02, 1e-3},
      {Classification::Post, Interpolation::Cubic, false, false, false, 0.02, 1e-3},
      {Classification::Post, Interpolation::Linear, true, false, false, 0.03, 2e-3},
      {Classification::Post, Interpolation::Linear, true, true, true, 0.03, 2e-3},
      {Classification::Pre, Interpolation::Linear, false, false, false, 0.02, 1e-3},
      {Classification::Pre, Interpolation::Nearest, true, true, false, 0.03, 2e-3},
  };
  for (const Case& c : cases) {
    render::VolumeRenderSettings s = test::vesselDvrSettings();
    s.classification = c.classification;
    s.interpolation = c.interpolation;
    s.shading = c.shading;
    s.gradient = c.sobel ? render::GradientOperator::Sobel : render::GradientOperator::CentralDifference;
    s.earlyTerminationTransmittance = 0.0;
    auto camera = test::orbitCamera(vessels(), 35, 15, 40, 32, c.orthographic);
    const auto [gpu, cpu] = f.both(vessels(), *camera, s, 40, 32);
    const Difference d = compare(gpu, cpu, 0, 4);
    INFO(render::classificationName(c.classification) << " " << render::interpolationName(c.interpolation)
                                                      << (c.shading ? " shaded" : "") << (c.sobel ? " sobel" : "")
                                                      << (c.orthographic ? " orthographic" : " perspective") << ": max "
                                                      << d.max << " mean " << d.mean);
    CHECK(d.max <= c.maxError);
    CHECK(d.mean <= c.meanError);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU 2-D transfer functions (gradient factor, widgets) match the reference", "[gpu][volume][reference][widgets]") {
  AF_REQUIRE_GPU();
  Fixture f(vessels());
  // Beyond the 1-D case's errors, the |gradient| of the classification carries the sampler's
  // error (2 x 1/512 of a neighbour difference over a 2-voxel baseline: about 0.5 per mm at the
  // walls), and the widgets go through their 512 x 256 table: bilinear between exact entries,
  // whose error is largest where the triangle is narrow (low |g|, where it is 0.7 value units
  // wide per table row) and at the box's ramps; both are a fraction of the 1-D bounds.
  struct Case {
    const char* name;
    bool factor, widgets, oneD, shading, orthographic, sobel;
  };
  const Case cases[] = {{"gradient factor", true, false, true, false, false, false},
                        {"widgets over the 1-D function", false, true, true, false, false, false},
                        {"widgets and factor, shaded, Sobel, orthographic", true, true, true, true, true, true},
                        {"widgets alone, shaded", false, true, false, true, false, false}};
  for (const Case& c : cases) {
    render::VolumeRenderSettings s = test::vesselDvrSettings();
    if (c.factor) s.gradientOpacity = {{0.0, 0.1}, {150.0, 1.0}};
    if (c.widgets) s.widgets = test::vesselWidgets();
    if (!c.oneD) s.transferFunction = test::transparentTf(0.0, 400.0);
    s.shading = c.shading;
    s.gradient = c.sobel ? render::GradientOperator::Sobel : render::GradientOperator::CentralDifference;
    s.earlyTerminationTransmittance = 0.0;
    auto camera = test::orbitCamera(vessels(), 35, 15, 40, 32, c.orthographic);
    const auto [gpu, cpu] = f.both(vessels(), *camera, s, 40, 32);
    const Difference d = compare(gpu, cpu, 0, 4);
    const double opacity = test::meanAlpha(cpu);
    INFO(c.name << ": max " << d.max << " mean " << d.mean << ", mean opacity " << opacity);
    CHECK(opacity > 0.01);  // the function shows something (the vessels cover a few per cent of the view)
    CHECK(d.max <= 0.03);
    CHECK(d.mean <= 2e-3);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU pre-integrated DVR matches the exactly integrated reference", "[gpu][volume][reference]") {
  AF_REQUIRE_GPU();
  Fixture f(vessels());
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  s.classification = Classification::Preintegrated;
  s.earlyTerminationTransmittance = 0.0;
  for (double step : {0.4, 1.5}) {
    s.stepMm = step;
    auto camera = test::orbitCamera(vessels(), -20, 25, 40, 32);
    const auto [gpu, cpu] = f.both(vessels(), *camera, s, 40, 32);
    const Difference d = compare(gpu, cpu, 0, 4);
    // The GPU looks segments up in a 256 x 256 table, bilinearly: the tf coordinate of a
    // segment's ends is quantised to 1/255 of the function's range (400/255 = 1.6 units), where
    // the extinction changes by up to 1.1/80 x 1.6 = 0.022 per mm; over a 1.5 mm segment that
    // is 0.03 in alpha at the steepest entries, on top of the sampling error above.
    INFO("step " << step << ": max " << d.max << " mean " << d.mean);
    CHECK(d.max <= 0.05);
    CHECK(d.mean <= 3e-3);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("pre-integration beats post-classification at the same large step on a high-frequency function",
          "[gpu][volume][reference]") {
  AF_REQUIRE_GPU();
  Fixture f(vessels());
  // Three thin opaque bands across the value range: at a 2 mm step post-classification
  // misses most band crossings ("wood grain"); pre-integration integrates them.
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  std::vector<render::TransferPoint> points{{0.0, {0, 0, 0}, 0.0}};
  for (double centre : {150.0, 250.0, 350.0}) {
    points.push_back({centre - 12.0, {0.2, 0.4, 1.0}, 0.0});
    points.push_back({centre, {1.0, 0.8, 0.3}, 2.0});
    points.push_back({centre + 12.0, {0.2, 0.4, 1.0}, 0.0});
  }
  points.push_back({400.0, {0, 0, 0}, 0.0});
  s.transferFunction = render::TransferFunction::create(points).value();
  s.earlyTerminationTransmittance = 0.0;
  auto camera = test::orbitCamera(vessels(), 10, 5, 40, 32);
  s.stepMm = 0.02;
  render::reference::ReferenceOptions options;
  const Image truth = render::reference::referenceVolumeRender(vessels(), *camera, s, 40, 32, options).value();
  s.stepMm = 2.0;
  s.classification = Classification::Post;
  const Image post = f.raycaster->renderImage(*camera, s, 40, 32).value().rgba;
  s.classification = Classification::Preintegrated;
  const Image pre = f.raycaster->renderImage(*camera, s, 40, 32).value().rgba;
  const Difference dPost = compare(post, truth, 0, 3), dPre = compare(pre, truth, 0, 3);
  INFO("mean error at 2 mm: post " << dPost.mean << ", pre-integrated " << dPre.mean);
  CHECK(dPre.mean < 0.5 * dPost.mean);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU scalar modes match the reference", "[gpu][volume][reference]") {
  AF_REQUIRE_GPU();
  Fixture f(vessels());
  // Values compared in alpha as a fraction of the 400 range: the sampler's error (1/512 of
  // 0.3 of the range = 6e-4) plus float sums; CVP's first local maximum can move to a
  // neighbouring sample where two samples tie within that error (a plateau), changing the value
  // by up to the difference between neighbouring samples: allowed for 1 % of the pixels.
  for (CompositeMode mode : {CompositeMode::Mip, CompositeMode::MinIp, CompositeMode::XrayAverage,
                             CompositeMode::XraySum, CompositeMode::Cvp})
    for (Interpolation interpolation : {Interpolation::Nearest, Interpolation::Linear, Interpolation::Cubic}) {
      render::VolumeRenderSettings s = test::vesselDvrSettings();
      s.mode = mode;
      s.interpolation = interpolation;
      auto camera = test::orbitCamera(vessels(), 60, -10, 40, 32, interpolation == Interpolation::Nearest);
      const auto [gpu, cpu] = f.both(vessels(), *camera, s, 40, 32);
      double scale = 400.0;
      if (mode == CompositeMode::XraySum) scale = 1.0;  // optical depth, about 0.05
      int outliers = 0;
      double worst = 0.0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 40; ++x) {
          const double e = std::abs(double(gpu.at(x, y, 3)) - cpu.at(x, y, 3)) / scale;
          if (e > 2e-3) ++outliers;
          worst = std::max(worst, e);
        }
      INFO(render::compositeModeName(mode) << " " << render::interpolationName(interpolation) << ": worst " << worst
                                           << ", pixels over 2e-3: " << outliers);
      CHECK(outliers <= (mode == CompositeMode::Cvp ? 13 : 0));
      CHECK(compare(gpu, cpu, 0, 3).max <= 5e-3 + (mode == CompositeMode::Cvp ? 0.5 : 0.0));
    }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU iso-surface hits where the reference does, shaded alike", "[gpu][volume][reference]") {
  AF_REQUIRE_GPU();
  Fixture f(vessels());
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  s.mode = CompositeMode::Iso;
  s.depthShading = 0.5;
  auto camera = test::orbitCamera(vessels(), -50, 20, 40, 32);
  render::setDepthRangeFromVolume(vessels(), *camera, s);
  // Against the GPU's own algorithm (6 bisections + secant) in double: hits agree except where
  // a ray grazes the surface (the first sample over the iso value can change with the value
  // error); colours differ by the normal's error.
  const auto [gpu, cpu] = f.both(vessels(), *camera, s, 40, 32, false);
  int disagree = 0, hits = 0;
  double worst = 0.0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 40; ++x) {
      const bool g = gpu.at(x, y, 3) > 0.5f, c = cpu.at(x, y, 3) > 0.5;
      hits += c;
      disagree += g != c;
      if (g && c)
        for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(double(gpu.at(x, y, ch)) - cpu.at(x, y, ch)));
    }
  INFO("hits " << hits << ", disagreeing pixels " << disagree << ", worst colour difference " << worst);
  CHECK(hits > 20);
  CHECK(disagree <= 2);
  CHECK(worst <= 0.03);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU gradients give the exact normal of a linear field for every operator and interpolation",
          "[gpu][volume]") {
  AF_REQUIRE_GPU();
  // value = g . x + c: the iso-surface is the plane g . x = iso - c, its normal -g/|g|, so the
  // shaded colour under an orthographic headlight along d is rgb (ka + kd c) + ks c^n with
  // c = |g . d| / |g|, the same at every hit pixel. Central differences and Sobel are exact on
  // a linear field; the cubic B-spline reproduces it (away from the clamped edges).
  const Vec3 g(3.0, -1.5, 2.0);
  const Volume volume = test::makeLinearVolume(g, 50.0, 24);
  Fixture f(volume);
  for (auto op : {render::GradientOperator::CentralDifference, render::GradientOperator::Sobel})
    for (Interpolation interpolation : {Interpolation::Linear, Interpolation::Cubic}) {
      render::VolumeRenderSettings s;
      s.mode = CompositeMode::Iso;
      s.gradient = op;
      s.interpolation = interpolation;
      s.isoValue = 50.0;  // the plane through the world origin
      s.stepMm = 0.3;
      s.surfaceRgb = {0.8, 0.6, 0.4};
      geometry::OrthographicParams o;
      o.centerMm = {0.0, 0.0, 0.0};
      o.direction = {0.3, 1.0, -0.2};
      o.pixelMm = 0.25;
      o.width = o.height = 16;  // a 4 mm patch around the origin, far from the volume's edges
      o.backMm = 100.0;
      const auto camera = geometry::OrthographicCamera::create(o).value();
      const Image image = f.raycaster->renderImage(camera, s, 16, 16).value().rgba;
      const double cosine = std::abs(glm::dot(g, glm::normalize(o.direction))) / glm::length(g);
      const render::ShadingParams sh;
      double worst = 0.0;
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
          REQUIRE(image.at(x, y, 3) == 1.0f);
          for (int c = 0; c < 3; ++c) {
            const double expected = s.surfaceRgb[size_t(c)] * (sh.ambient + sh.diffuse * cosine) +
                                    sh.specular * std::pow(cosine, sh.shininess);
            worst = std::max(worst, std::abs(image.at(x, y, c) - expected));
          }
        }
      INFO((op == render::GradientOperator::Sobel ? "sobel " : "central ") << render::interpolationName(interpolation)
                                                                            << ": worst " << worst);
      // The sampler's 8-bit sub-texel weights put each filtered value off by up to 1/256 of its
      // neighbour difference (here about 4 units): each gradient component is off by up to
      // 0.4 % of itself, the normal's cosine by up to 0.7 %, the colour (diffuse 0.7 times the
      // cosine, plus the specular term's 24 c^23 dc) by up to 1e-2. Measured: 5.1e-3 for all
      // four, the same pixel: the sampler, not the operator.
      CHECK(worst <= 1e-2);
    }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the C-arm camera renders the volume in the C-arm's projection", "[gpu][volume][reference]") {
  AF_REQUIRE_GPU();
  Fixture f(vessels());
  geometry::CarmPose pose;
  pose.primaryDeg = 30.0;
  pose.secondaryDeg = -15.0;
  pose.sidMm = 1000.0;
  pose.sodMm = 700.0;
  pose.detectorWidthPx = 40;
  pose.detectorHeightPx = 32;
  pose.pixelPitchMm = {1.6, 1.6};
  pose.isocenterMm = vessels().centerWorld();
  const geometry::CarmCamera camera(geometry::computeCarmGeometry(pose).value());
  render::VolumeRenderSettings s = test::vesselDvrSettings();
  s.earlyTerminationTransmittance = 0.0;
  const auto [gpu, cpu] = f.both(vessels(), camera, s, 40, 32);
  const Difference d = compare(gpu, cpu, 0, 4);
  INFO("max " << d.max << " mean " << d.mean);
  CHECK(d.max <= 0.02);
  CHECK(d.mean <= 1e-3);
  double covered = 0.0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 40; ++x) covered += cpu.at(x, y, 3) > 0.1;
  CHECK(covered > 20);  // the vessels are in view
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

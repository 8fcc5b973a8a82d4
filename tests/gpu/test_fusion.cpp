// The fusion render pass against CPU references: stencil regions, per-region blend, fluoroscopy
// processing, slab compositing and depth order, mesh silhouette, and cached frames.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/fluoro_reference.h"
#include "core/mesh_topology.h"
#include "core/slab_reference.h"
#include "gpu/fusion_scene.h"
#include "gpu/gpu_fixture.h"
#include "render/fusion_renderer.h"
#include "render/preintegration.h"

using namespace af;

namespace {

FluoroBlendSettings testBlend() {
  FluoroBlendSettings b;
  b.regions[0] = {0.0, 0.6, false};  // background: dimmed raw fluoroscopy
  b.regions[1] = {0.5, 0.7, true};   // vessel: mesh colour plus sharpened, smoothed frame
  b.regions[2] = {0.9, 0.2, false};  // slab: fluoroscopy suppressed
  b.tint = {1.0, 1.0, 1.0};
  b.temporalWeight = 0.5;
  b.sharpenAmount = 1.5;
  return b;
}

render::SoftTissueLayer tissueLayer(const Volume& volume, const render::Slab& slab) {
  render::SoftTissueLayer layer;
  layer.volume = &volume;
  layer.slab = slab;
  layer.transferFunction = render::TransferFunction::create({{-1000, {0, 0, 0}, 0.0},
                                                             {0, {0, 0, 0}, 0.0},
                                                             {40, {0.2, 0.6, 1.0}, 0.02},
                                                             {80, {1.0, 0.9, 0.2}, 0.15}})
                               .value();
  return layer;
}

double iou(const std::vector<bool>& a, const std::vector<bool>& b) {
  size_t inter = 0, uni = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    inter += a[i] && b[i];
    uni += a[i] || b[i];
  }
  return uni ? double(inter) / double(uni) : 1.0;
}


// The double compositor's input for the tissue volume's slab under the C-arm: the same region
// (grid and slab faces), sample planes every 2 mm / samplesPerVoxel within +-60 mm of the
// isocenter depth, point classification by the layer's transfer function.
SlabReferenceInput slabReference(const Volume& tissue, const render::Slab& slab, const geometry::CarmGeometry& g,
                                 const render::SoftTissueLayer& layer) {
  SlabReferenceInput in;
  in.volume = &tissue;
  std::vector<render::HalfSpace> region = render::gridHalfSpaces(tissue.dims(), tissue.worldFromVoxel());
  for (const auto& h : render::slabHalfSpaces(slab)) region.push_back(h);
  for (const auto& h : region) in.halfSpaces.push_back({h.normal, h.offset});
  in.sourceMm = g.sourceWorld;
  in.centralRay = -g.detectorNormalWorld;
  const double spacing = 2.0 / layer.samplesPerVoxel;
  in.sliceSpacingMm = spacing;
  const double centreDepth = glm::dot(-g.sourceWorld, in.centralRay);
  for (int k = int(std::floor((centreDepth + 60) / spacing)); k >= int(std::ceil((centreDepth - 60) / spacing)); --k)
    in.sliceDepthsMm.push_back(k * spacing);
  const render::TransferFunction tf = layer.transferFunction;
  in.classify = [tf](double v) { return tf.tableLookup(v); };
  in.pixelWorld = [g](int x, int y) { return geometry::pixelToDetectorPointWorld(g, Vec2(x, y)); };
  in.width = g.widthPx;
  in.height = g.heightPx;
  return in;
}

}  // namespace

TEST_CASE("fusion: every region's blend equals the CPU compositor", "[gpu][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const auto g = test::smallCarm(20, 10);
  auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
  // The mesh straddles the tissue ball's edge so that all three regions appear.
  const Mesh mesh = test::sphereMesh({0, 0, 34}, 10);
  const Volume tissue = test::tissueBall({0, 0, 0});
  REQUIRE(renderer->setMesh(&mesh).ok());
  render::Slab slab{{0, 0, 0}, {0, 1, 0}, 30.0};
  const auto layer = tissueLayer(tissue, slab);
  REQUIRE(renderer->setSoftTissue(&layer).ok());
  const FluoroBlendSettings blend = testBlend();

  std::vector<double> state;
  for (int f = 0; f < 3; ++f) {
    const Image frame = test::testFluoroFrame(g.widthPx, g.heightPx, f);
    auto out = renderer->render(g, &frame, blend, f == 0);
    REQUIRE(out.ok());
    referenceTemporalFilter(frame, f == 0 ? 1.0 : blend.temporalWeight, state);
    const Image processedCpu = referenceUnsharp(state, g.widthPx, g.heightPx, blend.sharpenAmount);
    const Image processedGpu = renderer->readProcessedFluoro().value();
    double processedError = 0.0;
    for (size_t i = 0; i < processedCpu.pixels.size(); ++i)
      processedError = std::max(processedError, double(std::abs(processedCpu.pixels[i] - processedGpu.pixels[i])));
    CHECK(processedError < 1e-5);  // float vs double over a 3x3 stencil

    const Image layerImage = renderer->readLayer().value();
    const std::vector<uint8_t> stencil = renderer->readStencil().value();
    const Image expected = referenceRegionBlend(layerImage, stencil, frame, processedGpu, blend);
    int counts[3] = {0, 0, 0};
    double error = 0.0;
    for (size_t i = 0; i < stencil.size(); ++i) {
      REQUIRE(stencil[i] <= 2);
      ++counts[stencil[i]];
      for (int c = 0; c < 3; ++c) error = std::max(error, double(std::abs(expected.pixels[i * 3 + c] - out->rgb.pixels[i * 3 + c])));
    }
    // The output attachment is 8-bit: half a quantisation step plus float rounding.
    CHECK(error <= 0.5 / 255.0 + 1e-4);
    CHECK(counts[0] > 0);
    CHECK(counts[1] > 0);
    CHECK(counts[2] > 0);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("fusion: mesh silhouette and S1 labels match the CPU projection of the mesh", "[gpu][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  for (auto [primary, secondary] : {std::pair{0.0, 0.0}, {45.0, -20.0}, {-90.0, 30.0}}) {
    const auto g = test::smallCarm(primary, secondary);
    auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
    const Mesh mesh = test::sphereMesh({6, -4, 9}, 14);
    REQUIRE(renderer->setMesh(&mesh).ok());
    const Image frame = test::testFluoroFrame(g.widthPx, g.heightPx, 0);
    REQUIRE(renderer->render(g, &frame, testBlend(), true).ok());
    const std::vector<uint8_t> stencil = renderer->readStencil().value();
    const std::vector<double> depth = test::rasterizeMeshDepth(g, mesh);
    std::vector<bool> gpuMask(stencil.size()), cpuMask(stencil.size());
    for (size_t i = 0; i < stencil.size(); ++i) {
      gpuMask[i] = stencil[i] == uint8_t(FusionRegion::Vessel);
      cpuMask[i] = std::isfinite(depth[i]);
    }
    INFO("pose " << primary << " / " << secondary);
    CHECK(iou(gpuMask, cpuMask) > 0.98);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("fusion: back faces of a closed mesh are culled without changing the image", "[gpu][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const Mesh closed = test::sphereMesh({3, -2, 5}, 12);
  REQUIRE(analyzeTopology(closed).consistentlyOriented());
  for (auto [primary, secondary] : {std::pair{0.0, 0.0}, {60.0, 25.0}, {-120.0, -35.0}, {180.0, 0.0}}) {
    const auto g = test::smallCarm(primary, secondary);
    // The same sphere opened by removing the triangle farthest from the source: it is hidden
    // behind the front of the sphere, so both images must agree, but only the closed one is culled.
    Mesh open = closed;
    size_t farthest = 0;
    double farthestDistance = -1.0;
    for (size_t t = 0; t < open.indices.size(); t += 3) {
      const Vec3 centre = (Vec3(open.positionsMm[open.indices[t]]) + Vec3(open.positionsMm[open.indices[t + 1]]) +
                           Vec3(open.positionsMm[open.indices[t + 2]])) / 3.0;
      const double d = glm::length(centre - g.sourceWorld);
      if (d > farthestDistance) farthestDistance = d, farthest = t;
    }
    open.indices.erase(open.indices.begin() + std::ptrdiff_t(farthest), open.indices.begin() + std::ptrdiff_t(farthest) + 3);
    const Image frame = test::testFluoroFrame(g.widthPx, g.heightPx, 0);
    std::vector<float> images[2];
    std::vector<uint8_t> stencils[2];
    for (int variant = 0; variant < 2; ++variant) {
      auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
      REQUIRE(renderer->setMesh(variant == 0 ? &closed : &open).ok());
      CHECK(renderer->meshBackFacesCulled() == (variant == 0));
      images[variant] = renderer->render(g, &frame, testBlend(), true).value().rgb.pixels;
      stencils[variant] = renderer->readStencil().value();
    }
    INFO("pose " << primary << " / " << secondary);
    CHECK(std::count(stencils[0].begin(), stencils[0].end(), uint8_t(FusionRegion::Vessel)) > 100);
    CHECK(stencils[0] == stencils[1]);
    CHECK(images[0] == images[1]);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("fusion: slab compositing matches the CPU reference and respects mesh depth", "[gpu][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const auto g = test::smallCarm(0, 0);
  const Volume tissue = test::tissueBall({0, 0, 0});
  const Mesh mesh = test::sphereMesh({0, 0, 0}, 8);
  const Vec3 ray = -g.detectorNormalWorld;  // +y at 0/0

  // Mesh colour at its centre pixel for: no slab, slab entirely behind the mesh, slab around it.
  auto centrePixel = [&](const render::Slab* slab, Image* layerOut) {
    auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
    REQUIRE(renderer->setMesh(&mesh).ok());
    render::SoftTissueLayer layer;
    if (slab) {
      layer = tissueLayer(tissue, *slab);
      REQUIRE(renderer->setSoftTissue(&layer).ok());
    }
    FluoroBlendSettings blend;
    for (auto& r : blend.regions) r = {1.0, 0.0, false};  // show the layer only
    const Image frame(g.widthPx, g.heightPx);
    auto out = renderer->render(g, &frame, blend, true).value();
    if (layerOut) *layerOut = renderer->readLayer().value();
    const int c = g.widthPx / 2;
    return std::array<float, 3>{out.rgb.at(c, c, 0), out.rgb.at(c, c, 1), out.rgb.at(c, c, 2)};
  };
  const auto alone = centrePixel(nullptr, nullptr);
  const render::Slab behind{ray * 20.0, ray, 16.0};  // 12..28 mm behind the isocenter
  const render::Slab around{{0, 0, 0}, ray, 30.0};
  const auto withBehind = centrePixel(&behind, nullptr);
  Image aroundLayer;
  const auto withAround = centrePixel(&around, &aroundLayer);
  CHECK(withBehind == alone);  // every slab sample there lies behind the mesh: depth test fails
  CHECK(withAround != alone);  // the front half of the slab dims and tints the mesh
  CHECK(withAround[0] < alone[0]);

  // Full image against the CPU compositor, point and pre-integrated classification.
  for (bool preintegrated : {false, true}) {
  auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
  auto layer = tissueLayer(tissue, around);
  layer.cullTransparentSlices = false;  // the reference composites every slice plane
  layer.preintegrated = preintegrated;
  REQUIRE(renderer->setSoftTissue(&layer).ok());
  FluoroBlendSettings blend;
  for (auto& r : blend.regions) r = {1.0, 0.0, false};
  const Image frame(g.widthPx, g.heightPx);
  auto out = renderer->render(g, &frame, blend, true);
  REQUIRE(out.ok());
  const Image gpuLayer = renderer->readLayer().value();
  const std::vector<uint8_t> stencil = renderer->readStencil().value();

  SlabReferenceInput in = slabReference(tissue, around, g, layer);
  const double spacing = in.sliceSpacingMm;
  const render::PreintegrationTable table = render::PreintegrationTable::build(layer.transferFunction, spacing);
  if (preintegrated)
    in.classifySegment = [&](double f, double b, double ds) { return table.lookup(f, b, ds, layer.transferFunction); };
  Image cpuLayer(g.widthPx, g.heightPx, 4);
  const std::vector<double> noMesh(size_t(g.widthPx) * g.heightPx, std::numeric_limits<double>::infinity());
  const std::vector<int> contributions = referenceSlabComposite(in, noMesh, cpuLayer);

  double maxError = 0.0, sumError = 0.0;
  int labelMismatch = 0;
  for (size_t i = 0; i < stencil.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      const double e = std::abs(double(cpuLayer.pixels[i * 4 + c]) - gpuLayer.pixels[i * 4 + c]);
      maxError = std::max(maxError, e);
      sumError += e;
    }
    labelMismatch += (contributions[i] > 0) != (stencil[i] == uint8_t(FusionRegion::Slab));
  }
  INFO((preintegrated ? "pre-integrated" : "point") << " max " << maxError << " mean " << sumError / (4.0 * stencil.size()) << " label mismatches " << labelMismatch);
  // Same planes and classification; differences: float vs double sample positions, 8-bit sampler
  // weights, half-float attachment (1e-3 relative) and rasterization at polygon edges.
  CHECK(maxError < 0.02);
  CHECK(sumError / (4.0 * stencil.size()) < 2e-3);
  CHECK(labelMismatch <= int(0.01 * stencil.size()));
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("fusion: slab samples composite in front of the mesh like the CPU reference", "[gpu][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  // The whole image against the double compositor that starts from the mesh colour and takes
  // only the samples in front of the CPU mesh depth, with a slab oblique to the view.
  for (auto [primary, secondary] : {std::pair{0.0, 0.0}, {30.0, 20.0}}) {
    const auto g = test::smallCarm(primary, secondary);
    const Volume tissue = test::tissueBall({0, 0, 0});
    const Mesh mesh = test::sphereMesh({2, 0, 3}, 9);
    const render::Slab slab{{0, 0, 0}, {0.2, 1.0, 0.1}, 30.0};  // oblique to the view
    FluoroBlendSettings blend;
    for (auto& r : blend.regions) r = {1.0, 0.0, false};
    const Image frame(g.widthPx, g.heightPx);
    auto meshOnly = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
    REQUIRE(meshOnly->setMesh(&mesh).ok());
    REQUIRE(meshOnly->render(g, &frame, blend, true).ok());
    Image cpuLayer = meshOnly->readLayer().value();

    auto fused = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
    REQUIRE(fused->setMesh(&mesh).ok());
    auto layer = tissueLayer(tissue, slab);
    layer.cullTransparentSlices = false;
    REQUIRE(fused->setSoftTissue(&layer).ok());
    REQUIRE(fused->render(g, &frame, blend, true).ok());
    const Image gpuLayer = fused->readLayer().value();

    const SlabReferenceInput in = slabReference(tissue, slab, g, layer);
    const std::vector<double> meshDepth = test::rasterizeMeshDepth(g, mesh);
    referenceSlabComposite(in, meshDepth, cpuLayer);

    // Compare where the CPU and GPU meshes agree on coverage for the pixel and its neighbours
    // (silhouettes differ by rasterization rules).
    const int w = g.widthPx, h = g.heightPx;
    auto covered = [&](int x, int y) { return std::isfinite(meshDepth[size_t(y * w + x)]); };
    double maxError = 0.0;
    int compared = 0, inFrontOfMesh = 0;
    for (int y = 1; y + 1 < h; ++y)
      for (int x = 1; x + 1 < w; ++x) {
        const bool c = covered(x, y);
        if (covered(x - 1, y) != c || covered(x + 1, y) != c || covered(x, y - 1) != c || covered(x, y + 1) != c) continue;
        const size_t i = size_t(y * w + x);
        for (int ch = 0; ch < 4; ++ch)
          maxError = std::max(maxError, double(std::abs(cpuLayer.pixels[i * 4 + ch] - gpuLayer.pixels[i * 4 + ch])));
        ++compared;
        inFrontOfMesh += c && std::abs(cpuLayer.pixels[i * 4 + 1] - meshOnly->readLayer().value().pixels[i * 4 + 1]) > 0.01f;
      }
    INFO("pose " << primary << "/" << secondary << ": max error " << maxError << " over " << compared << " pixels, "
                 << inFrontOfMesh << " mesh pixels tinted by the slab");
    CHECK(compared > w * h / 2);
    CHECK(inFrontOfMesh > 50);
    CHECK(maxError < 0.02);  // the bound of the slab-only comparison above
    WARN("slab over mesh, pose " << primary << "/" << secondary << ": max error " << maxError << " over " << compared
                                 << " pixels, " << inFrontOfMesh << " mesh pixels tinted");
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("fusion: a fluoroscopy-only frame reuses the cached layers and equals a full re-render", "[gpu][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const auto g = test::smallCarm(30, 15);
  const Mesh mesh = test::sphereMesh({0, 0, 0}, 12);
  const Volume tissue = test::tissueBall({0, 0, 0});
  const auto layer = tissueLayer(tissue, {{0, 0, 0}, {0.3, 1, 0}, 24.0});
  auto cached = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
  auto full = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
  for (auto* r : {cached.get(), full.get()}) {
    REQUIRE(r->setMesh(&mesh).ok());
    REQUIRE(r->setSoftTissue(&layer).ok());
  }
  const FluoroBlendSettings blend = testBlend();
  for (int f = 0; f < 4; ++f) {
    const Image frame = test::testFluoroFrame(g.widthPx, g.heightPx, f);
    auto a = cached->render(g, &frame, blend, f == 0).value();
    auto b = full->render(g, &frame, blend, true).value();
    CHECK(a.timings.layersRendered == (f == 0));
    CHECK(b.timings.layersRendered);
    CHECK(a.rgb.pixels == b.rgb.pixels);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("fusion: absent layers are skipped and bad settings are refused", "[gpu][fusion]") {
  AF_REQUIRE_GPU();
  vk::Context& ctx = test::gpu();
  const auto g = test::smallCarm(0, 0);
  auto renderer = render::FusionRenderer::create(ctx, g.widthPx, g.heightPx).value();
  const Image frame = test::testFluoroFrame(g.widthPx, g.heightPx, 0);
  auto out = renderer->render(g, &frame, testBlend(), true);
  REQUIRE(out.ok());
  const std::vector<uint8_t> stencil = renderer->readStencil().value();
  CHECK(std::all_of(stencil.begin(), stencil.end(), [](uint8_t s) { return s == 0; }));
  CHECK(out->timings.slicesDrawn == 0);
  // Background rule only: 0.6 * raw.
  CHECK(out->rgb.at(10, 20, 1) == Approx(std::round(0.6 * frame.at(10, 20) * 255.0) / 255.0).margin(1.0 / 255.0));

  FluoroBlendSettings bad = testBlend();
  bad.temporalWeight = 0.0;
  CHECK_FALSE(renderer->render(g, &frame, bad, true).ok());
  const Image wrongSize(10, 10);
  CHECK_FALSE(renderer->render(g, &wrongSize, testBlend(), true).ok());
  render::Slab badSlab{{0, 0, 0}, {0, 0, 0}, 10};
  const Volume tissue = test::tissueBall();
  auto layer = tissueLayer(tissue, badSlab);
  CHECK_FALSE(renderer->setSoftTissue(&layer).ok());
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

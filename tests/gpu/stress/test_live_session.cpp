// The live session through injected failures: every call delivers a frame, the failure is
// reported and drawn on the frame, recovery runs beside the frames (they keep coming while it
// runs), and the fused view after recovery is the one before the failure. Also: the CPU
// live-only frames are the GPU live-only frames (the viewer cannot tell which path it got).
#include <catch2/catch.hpp>

#include <thread>

#include "apps/session/cpu_fluoro_path.h"
#include "apps/session/frame_helpers.h"
#include "apps/session/live_session.h"
#include "apps/session/status_banner.h"
#include "core/image_resample.h"
#include "gpu/fusion_scene.h"
#include "gpu_fixture.h"
#include "vk/vk_check.h"

using namespace af;
using namespace af::app;

namespace {

constexpr int kPx = 48;

geometry::CarmPose pose() {
  geometry::CarmPose p;
  p.primaryDeg = 20;
  p.secondaryDeg = 10;
  p.detectorWidthPx = p.detectorHeightPx = kPx;
  p.pixelPitchMm = {144.0 / kPx, 144.0 / kPx};
  return p;
}

FluoroBlendSettings blend() {
  FluoroBlendSettings b;
  b.regions[0] = {1.0, 0.8, true};
  b.regions[1] = {0.7, 0.5, true};
  b.regions[2] = {0.8, 0.4, false};
  return b;
}

std::unique_ptr<LiveSession> makeSession(const Image& first, RebuildHook hook = {},
                                         LiveOnlyPath liveOnly = LiveOnlyPath::Gpu) {
  auto layers = std::make_shared<SessionLayers>();
  layers->mesh = layers->previewMesh = test::sphereMesh({0, 0, 20}, 10, 8, 16);
  layers->volume = test::tissueBall({0, 0, 0}, 4.0);
  LiveSessionOptions o;
  o.width = o.height = kPx;
  o.blend = blend();
  o.context.validation = true;
  o.retry = {20.0, 2.0, 200.0};
  o.liveOnly = liveOnly;  // Gpu: lavapipe would get the CPU path (Auto); the GPU one is under test
  o.rebuildHook = std::move(hook);
  const LiveInput in{pose(), render::Slab{{0, 0, 0}, {0, 1, 0}, 30.0}, &first, false};
  return std::make_unique<LiveSession>(o, std::make_unique<MemoryLayerSource>(layers), in);
}

struct Recovery {
  int framesWhileDown = 0;
  int framesRecovering = 0;  // delivered while a rebuild ran
  LiveFrame firstDown;
  bool recovered = false;
};

// Delivers frames every 10 ms until the fused view is back (or 30 s pass).
Recovery deliverUntilFused(LiveSession& s, const std::vector<Image>& frames, LiveInput in) {
  Recovery r;
  for (int n = 0; n < 3000; ++n) {
    in.fluoro = &frames[size_t(n) % frames.size()];
    LiveFrame f = s.deliver(in);
    REQUIRE(f.rgb.width == kPx);
    if (f.status.path == LivePath::Fused) {
      r.recovered = true;
      return r;
    }
    r.framesRecovering += f.status.state == LiveState::Recovering;
    if (r.framesWhileDown++ == 0) r.firstDown = std::move(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return r;
}

bool bannerOf(const Image& rgb, const BannerColour& c) {
  int strip = 0;
  for (int x = 0; x < rgb.width; ++x) strip += rgb.at(x, 0, 0) == c[0] && rgb.at(x, 0, 1) == c[1];
  return strip > rgb.width / 2;
}

}  // namespace

TEST_CASE("live session: a fault in a fused frame still delivers that frame, recovers in the background and "
          "brings the same layers back", "[gpu][stress][faults][live]") {
  AF_REQUIRE_GPU();
  std::vector<Image> frames;
  for (int f = 0; f < 4; ++f) frames.push_back(test::testFluoroFrame(kPx, kPx, f));
  struct Case {
    VkResult fault;
    LiveFailure kind;
    LivePath fallback;
    LiveOnlyPath liveOnly = LiveOnlyPath::Gpu;
  };
  // With the CPU live-only path (lavapipe's default) the layers of a stack that ran out of memory
  // are freed on the rebuild thread while the frames go on: the validation layer, on here, checks
  // that no Vulkan object is used by two threads at once.
  for (const Case c : {Case{VK_ERROR_DEVICE_LOST, LiveFailure::DeviceLost, LivePath::CpuFluoroOnly},
                       Case{VK_ERROR_OUT_OF_DEVICE_MEMORY, LiveFailure::OutOfDeviceMemory, LivePath::GpuFluoroOnly},
                       Case{VK_ERROR_OUT_OF_HOST_MEMORY, LiveFailure::OutOfHostMemory, LivePath::GpuFluoroOnly},
                       Case{VK_ERROR_OUT_OF_DEVICE_MEMORY, LiveFailure::OutOfDeviceMemory, LivePath::CpuFluoroOnly,
                            LiveOnlyPath::Cpu}}) {
    INFO(vk::resultName(c.fault) << (c.liveOnly == LiveOnlyPath::Cpu ? ", CPU live-only path" : ""));
    auto s = makeSession(frames[0], {}, c.liveOnly);
    LiveInput in{pose(), render::Slab{{0, 0, 0}, {0, 1, 0}, 30.0}, &frames[0], false};
    REQUIRE(s->waitUntilFull(in, 60000));
    const Image before = s->renderCheckFrame(in).value();
    for (int n = 0; n < 3; ++n) REQUIRE(s->deliver(in).status.path == LivePath::Fused);
    const int rebuilds = s->rebuildsStarted();

    vk::injectFaultOnThisThreadAfter(1, c.fault);  // the next Vulkan call of this thread
    const LiveFrame hit = s->deliver(in);
    CHECK(hit.status.path == c.fallback);
    CHECK(hit.status.state == LiveState::Degraded);
    CHECK(hit.status.failure == c.kind);
    CHECK(hit.status.text.find(c.kind == LiveFailure::DeviceLost ? "DEVICE LOST" : "OUT OF") != std::string::npos);
    CHECK(bannerOf(hit.rgb, c.fallback == LivePath::CpuFluoroOnly ? kBannerRed : kBannerAmber));
    REQUIRE(!s->failures().empty());
    CHECK(s->failures().back().message.find(vk::resultName(c.fault)) != std::string::npos);

    const Recovery r = deliverUntilFused(*s, frames, in);
    REQUIRE(r.recovered);
    // The rebuild ran beside the frames: they kept coming while it did.
    CHECK(r.framesWhileDown >= 2);
    CHECK(r.framesRecovering >= 1);
    CHECK(s->rebuildsStarted() == rebuilds + 1);
    in.fluoro = &frames[0];
    const Image after = s->renderCheckFrame(in).value();
    CHECK(compareImages(after, before).maxAbs <= 2.0 / 255.0);
  }
  vk::injectFaultOnThisThreadAfter(0, VK_SUCCESS);
}

TEST_CASE("live session: failing rebuilds back off, keep trying and end in the fused view", "[gpu][stress][faults][live]") {
  AF_REQUIRE_GPU();
  std::vector<Image> frames{test::testFluoroFrame(kPx, kPx, 0), test::testFluoroFrame(kPx, kPx, 1)};
  std::atomic<int> failuresLeft{0};
  auto s = makeSession(frames[0], [&](int, RebuildStage stage) {
    if (stage == RebuildStage::Device && failuresLeft.fetch_sub(1) > 0) vk::injectFaultOnThisThreadAfter(1, VK_ERROR_DEVICE_LOST);
  });
  LiveInput in{pose(), render::Slab{{0, 0, 0}, {0, 1, 0}, 30.0}, &frames[0], false};
  REQUIRE(s->waitUntilFull(in, 60000));
  failuresLeft = 3;
  vk::injectFaultOnThisThreadAfter(1, VK_ERROR_DEVICE_LOST);
  const Recovery r = deliverUntilFused(*s, frames, in);
  REQUIRE(r.recovered);
  CHECK(r.firstDown.status.path == LivePath::CpuFluoroOnly);
  // The running stack's failure, then three failed rebuilds 20, 40 and 80 ms apart at least.
  const auto& f = s->failures();
  REQUIRE(f.size() == 4);
  CHECK_FALSE(f[0].duringRecovery);
  for (size_t i = 1; i < 4; ++i) {
    CHECK(f[i].duringRecovery);
    CHECK(f[i].kind == LiveFailure::DeviceLost);
    CHECK(f[i].message.find("creating the Vulkan device failed") != std::string::npos);
  }
  const auto gap = [&](size_t i) { return std::chrono::duration<double, std::milli>(f[i + 1].at - f[i].at).count(); };
  CHECK(gap(1) >= 40.0);
  CHECK(gap(2) >= 80.0);
  CHECK(s->rebuildsStarted() == 1 + 4);
}

TEST_CASE("live session: the CPU live-only frames equal the GPU live-only frames", "[gpu][live]") {
  AF_REQUIRE_GPU();
  auto renderer = render::FusionRenderer::create(test::gpu(), kPx, kPx).value();
  const geometry::CarmGeometry g = geometry::computeCarmGeometry(pose()).value();
  CpuFluoroPath cpu;
  const FluoroBlendSettings b = blend();
  for (int f = 0; f < 4; ++f) {
    const Image frame = test::testFluoroFrame(kPx, kPx, f);
    const Image gpu = renderer->render(g, &frame, b, false, f == 0).value().rgb;
    const Image onCpu = cpu.render(frame, b);
    INFO("frame " << f);
    // The GPU frame is read back in 8 bits: half a step of rounding, and float against double.
    CHECK(compareImages(gpu, onCpu).maxAbs <= 1.0 / 255.0);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("live session: switching the mesh or slab off rebuilds the layers without it, live frames meanwhile, and "
          "back on gives the same fused view", "[gpu][live]") {
  AF_REQUIRE_GPU();
  const std::vector<Image> frames{test::testFluoroFrame(kPx, kPx, 0)};
  auto s = makeSession(frames[0]);
  LiveInput in{pose(), render::Slab{{0, 0, 0}, {0, 1, 0}, 30.0}, &frames[0], false};
  REQUIRE(s->waitUntilFull(in, 60000));
  const Image both = s->renderCheckFrame(in).value();
  auto viewWith = [&](bool mesh, bool slab) {
    s->showLayers(mesh, slab, in);
    // The layers stop being shown at once: the next frame is a live-only one with the banner.
    const LiveFrame f = s->deliver(in);
    CHECK(f.status.path != LivePath::Fused);
    CHECK(f.status.failure == LiveFailure::None);  // nothing failed: the layers are loading
    REQUIRE(s->waitUntilFull(in, 60000));
    return s->renderCheckFrame(in).value();
  };
  const Image noMesh = viewWith(false, true), noSlab = viewWith(true, false), again = viewWith(true, true);
  CHECK(compareImages(noMesh, both).meanAbs > 0.002);  // the sphere is gone
  CHECK(compareImages(noSlab, both).meanAbs > 0.002);  // the tissue ball is gone
  CHECK(compareImages(noMesh, noSlab).meanAbs > 0.002);
  CHECK(compareImages(again, both).maxAbs <= 1.0 / 255.0);
  CHECK(s->failures().empty());
  // A frame's own blend (the viewer's fluoroscopy switch) is the one applied.
  FluoroBlendSettings off = blend();
  for (RegionBlend& r : off.regions) r.fluoroWeight = 0.0;
  LiveInput dark = in;
  dark.blend = &off;
  CHECK(compareImages(s->renderCheckFrame(dark).value(), both).meanAbs > 0.002);
  CHECK(compareImages(s->renderCheckFrame(in).value(), both).maxAbs <= 1.0 / 255.0);
}

TEST_CASE("live session: layers without a slab (a scene with the mesh alone) give the fused view of the mesh",
          "[gpu][live]") {
  AF_REQUIRE_GPU();
  const std::vector<Image> frames{test::testFluoroFrame(kPx, kPx, 0)};
  auto layers = std::make_shared<SessionLayers>();
  layers->mesh = layers->previewMesh = test::sphereMesh({0, 0, 20}, 10, 8, 16);
  LiveSessionOptions o;
  o.width = o.height = kPx;
  o.blend = blend();
  o.context.validation = true;
  const LiveInput in{pose(), render::Slab{{0, 0, 0}, {0, 1, 0}, 30.0}, &frames[0], false};
  LiveSession s(o, std::make_unique<MemoryLayerSource>(layers), in);
  REQUIRE(s.waitUntilFull(in, 60000));
  // A slab change is no failure without a slab layer.
  LiveInput moved = in;
  moved.slab.centerMm = {0, 5, 0};
  CHECK(s.deliver(moved).status.path == LivePath::Fused);
  CHECK(s.deliver(moved).status.path == LivePath::Fused);
  CHECK(s.failures().empty());
  CpuFluoroPath cpu;
  CHECK(compareImages(s.renderCheckFrame(in).value(), cpu.render(frames[0], blend())).meanAbs > 0.002);  // the mesh is in it
}

TEST_CASE("live session: RGBA8 frames (a window's upload) are the float frames' bytes, moving ones at the reduced size",
          "[gpu][live]") {
  AF_REQUIRE_GPU();
  const std::vector<Image> frames{test::testFluoroFrame(kPx, kPx, 0)};
  auto layers = std::make_shared<SessionLayers>();
  layers->mesh = layers->previewMesh = test::sphereMesh({0, 0, 20}, 10, 8, 16);
  layers->volume = test::tissueBall({0, 0, 0}, 4.0);
  const LiveInput in{pose(), render::Slab{{0, 0, 0}, {0, 1, 0}, 30.0}, &frames[0], false};
  auto sessionWith = [&](bool rgba8) {
    LiveSessionOptions o;
    o.width = o.height = kPx;
    o.blend = blend();
    o.registrationUnconfirmed = true;  // the stripes are drawn into either kind of frame
    o.rgba8Frames = o.movingAtReducedSize = rgba8;
    auto s = std::make_unique<LiveSession>(o, std::make_unique<MemoryLayerSource>(layers), in);
    REQUIRE(s->waitUntilFull(in, 60000));
    return s;
  };
  auto floats = sessionWith(false), bytes = sessionWith(true);
  const LiveFrame f = floats->deliver(in), b = bytes->deliver(in);
  REQUIRE(f.status.path == LivePath::Fused);
  REQUIRE(b.status.path == LivePath::Fused);
  CHECK(b.rgb.pixels.empty());
  REQUIRE(b.rgba8Width == kPx);
  REQUIRE(b.rgba8.size() == size_t(kPx * kPx * 4));
  // Every byte is the float frame's value in 8 bits (the stripes' amber 0.7 is 179 or 178).
  CHECK(compareImages(imageOfRgba8(b.rgba8, kPx, kPx), f.rgb).maxAbs <= 1.0 / 255.0 + 1e-6);
  LiveInput moving = in;
  moving.moving = true;
  const LiveFrame m = bytes->deliver(moving);
  CHECK(m.status.path == LivePath::Fused);
  CHECK(m.rgba8Width == kPx / 2);
  CHECK(m.rgba8Height == kPx / 2);
  CHECK(m.rgba8.size() == size_t(kPx * kPx));
  // The check frame of an RGBA8 session is a float image too.
  CHECK(compareImages(bytes->renderCheckFrame(in).value(), floats->renderCheckFrame(in).value()).maxAbs <= 1.0 / 255.0 + 1e-6);
}

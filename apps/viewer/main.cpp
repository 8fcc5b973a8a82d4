// angiofuse-viewer: the fused view of the phantom session in a window. Drag with the left
// button to turn the C-arm, the wheel moves the slab, R resets, space pauses the fluoroscopy,
// Esc quits. --frames N renders N frames (with a scripted C-arm turn and slab move in the
// middle, as if dragged) and prints a JSON summary: the smoke test under Xvfb.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "apps/cli/cli_values.h"
#include "apps/session/frame_helpers.h"
#include "apps/session/phantom_session.h"
#include "apps/viewer/viewer_session.h"
#include "core/timing.h"
#include "platform/window.h"
#include "vk/context.h"
#include "vk/swapchain.h"
#include "vk/vk_check.h"

using namespace af;

namespace {

struct ViewerArgs {
  std::string size = "small";
  int width = 512, height = 512;
  int frames = 0;  // 0: until the window closes
  double fps = 15.0;
  bool validation = false;
  app::FaultInjectionOptions fault;  // armed after the first frame (testing)
};

template <typename T>
T valueOrThrow(Result<T> r) {
  if (!r.ok()) throw std::runtime_error(r.error().message);
  return std::move(r).value();
}
void throwIfError(const Status& s) {
  if (!s.ok()) throw std::runtime_error(s.error().message);
}

// The scripted input of --frames runs: a 10-frame drag, a pause, two wheel steps.
platform::InputEvents scripted(int frame, int total) {
  platform::InputEvents e;
  const int start = total / 3;
  if (frame >= start && frame < start + 10) e.dragX = 8.0, e.dragging = true;
  if (frame == start + 20 || frame == start + 21) e.scroll = 1.0;
  return e;
}

int run(const ViewerArgs& a) {
  auto window = valueOrThrow(platform::Window::create("angiofuse", a.width, a.height));
  vk::ContextOptions co;
  co.validation = a.validation;
  co.instanceExtensions = platform::Window::requiredInstanceExtensions();
  co.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  auto ctx = valueOrThrow(vk::Context::create(co));
  const VkSurfaceKHR surface = valueOrThrow(window->createSurface(ctx->instance()));
  struct SurfaceRelease {  // the surface goes before the instance, whatever ends run()
    platform::Window& w;
    ~SurfaceRelease() { w.destroySurface(); }
  } surfaceRelease{*window};
  auto swapchain = valueOrThrow(vk::Swapchain::create(*ctx, surface, uint32_t(a.width), uint32_t(a.height)));

  app::PhantomSessionOptions so;
  so.gridSize = a.size == "seed" ? 256 : 128;
  so.detectorWidthPx = a.width;
  so.detectorHeightPx = a.height;
  so.fluoroFrames = 16;  // the stream loops over these
  so.framesPerSecond = a.fps;
  auto session = valueOrThrow(app::buildPhantomSession(*ctx, so));
  std::vector<Image> fluoroFrames = valueOrThrow(app::simulateFluoroFrames(*session, so.fluoroFrames));
  const int movingFactor = 2;
  auto full = valueOrThrow(app::makeSessionRenderer(*ctx, *session, a.width, a.height, 1, 1.0));
  auto reduced = valueOrThrow(app::makeSessionRenderer(*ctx, *session, a.width, a.height, movingFactor, 1.0));
  app::ViewerSession view(*session, *full, *reduced, movingFactor, std::move(fluoroFrames), a.fps);

  std::map<std::string, std::vector<double>> frameMs;
  std::vector<double> presentMs;
  int rendered = 0;
  const auto start = std::chrono::steady_clock::now();
  bool armed = false;
  while (!window->shouldClose() && (a.frames == 0 || rendered < a.frames)) {
    platform::InputEvents input = window->poll();
    if (a.frames > 0) input = scripted(rendered, a.frames);
    // --frames runs take every iteration as a new fluoroscopy frame (session time in the middle
    // of frame `rendered`, so that rounding cannot repeat a frame index).
    const double seconds = a.frames > 0 ? (double(rendered) + 0.5) / a.fps : millisecondsSince(start) / 1000.0;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string category = valueOrThrow(view.step(input, seconds));
    if (category.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // nothing new to show
      continue;
    }
    frameMs[category].push_back(millisecondsSince(t0));
    const auto t1 = std::chrono::steady_clock::now();
    throwIfError(swapchain->present(view.rgba().data(), uint32_t(a.width), uint32_t(a.height)));
    presentMs.push_back(millisecondsSince(t1));
    ++rendered;
    if (!armed) {  // after the first frame, as the trace tool arms it after its warm-up
      a.fault.arm();
      armed = true;
    }
    if (rendered % 30 == 0) {
      char title[160];
      std::snprintf(title, sizeof title, "angiofuse  %s  LAO/RAO %.1f  CRA/CAU %.1f", category.c_str(),
                    view.pose().primaryDeg, view.pose().secondaryDeg);
      window->setTitle(title);
    }
  }
  const auto counts = ctx->validationCounts();
  if (counts.errors + counts.warnings > 0)
    throw std::runtime_error("the validation layer reported " + std::to_string(counts.errors) + " errors and " +
                             std::to_string(counts.warnings) + " warnings");
  nlohmann::json summary = {{"frames", rendered}, {"width", a.width}, {"height", a.height},
                            {"device", ctx->deviceName()}, {"present_p50_ms", app::percentiles(presentMs).p50},
                            {"validation", a.validation}};
  for (const auto& [category, ms] : frameMs) summary[category] = {{"frames", ms.size()}, {"p50_ms", app::percentiles(ms).p50}};
  std::printf("%s\n", summary.dump(2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"angiofuse-viewer: the fused view of the phantom session in a window"};
  ViewerArgs a;
  app.add_option("--size", a.size, "phantom size: small (128) or seed (256)")->check(CLI::IsMember({"small", "seed"}));
  app.add_option("--width", a.width, "detector (and window) width in pixels")->check(CLI::Range(64, 4096));
  app.add_option("--height", a.height, "detector (and window) height in pixels")->check(CLI::Range(64, 4096));
  app.add_option("--frames", a.frames, "render this many frames with scripted input, print a summary, exit")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--fps", a.fps, "fluoroscopy frame rate")->check(CLI::IsMember({7.5, 15.0, 30.0}));
  app.add_flag("--validation", a.validation, "Khronos validation layer on; any message fails the run");
  a.fault.addTo(app, "after the first frame");
  af::app::refuseEmptyAndNonFiniteValues(app);
  try {
    app.parse(argc, argv);
    return run(a);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "angiofuse-viewer: error: %s\n", e.what());
    return 1;
  }
}

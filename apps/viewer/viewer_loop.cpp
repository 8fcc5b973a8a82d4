#include "apps/viewer/viewer_loop.h"

#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "apps/viewer/angioscopy_view.h"
#include "apps/viewer/frame_composer.h"
#include "apps/viewer/fused_source.h"
#include "apps/viewer/panels.h"
#include "apps/viewer/view_overlay.h"
#include "apps/viewer/viewer_session.h"
#include "apps/viewer/viewer_summary.h"
#include "apps/viewer/volume_views.h"
#include "core/timing.h"
#include "io/image_io.h"
#include "platform/imgui_layer.h"
#include "platform/window.h"
#include "vk/context.h"
#include "vk/swapchain.h"
#include "vk/vk_check.h"

namespace af::app {

namespace {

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

// Writes the PNG beside its final name and renames it, so a reader never sees half a file.
void writeScreenshot(const Image& rgb, const std::string& path) {
  const std::filesystem::path final(path);
  const std::filesystem::path partial =
      final.parent_path() / ("." + final.stem().string() + ".partial-" + std::to_string(::getpid()) + ".png");
  throwIfError(io::writePng(rgb, partial.string(), {0.0, 1.0}, 8));
  std::error_code ec;
  std::filesystem::rename(partial, final, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw std::runtime_error("--screenshot: cannot write '" + path + "'");
  }
}

struct Views {
  std::unique_ptr<ViewerSession> fused;
  std::unique_ptr<VolumeViews> volumes;
  std::unique_ptr<AngioscopyView> angioscopy;
  std::string volumesMissing, angioscopyMissing;  // why a view is not available
};

Views makeViews(const vk::Context& ctx, const ViewerSource& source, ViewMode mode, FusedSessionOptions fused) {
  Views v;
  v.fused = valueOrThrow(ViewerSession::create(ctx, source.fused(), std::move(fused)));
  auto volumes = VolumeViews::create(ctx, source.volume());
  if (volumes.ok()) v.volumes = std::move(volumes).value();
  else v.volumesMissing = volumes.error().message;
  if (source.volume().volume) {
    std::optional<geometry::PinholeParams> start;
    const auto& view = source.volume().view;
    if (view && view->camera == scene::ViewCamera::Endoscope) start = view->endoscope;
    auto angio = AngioscopyView::create(ctx, *source.volume().volume, start);
    if (angio.ok()) v.angioscopy = std::move(angio).value();
    else v.angioscopyMissing = angio.error().message;
  } else {
    v.angioscopyMissing = v.volumesMissing;
  }
  if (!v.volumesMissing.empty()) std::fprintf(stderr, "angiofuse-viewer: no volume views: %s\n", v.volumesMissing.c_str());
  if (!v.angioscopyMissing.empty())
    std::fprintf(stderr, "angiofuse-viewer: no angioscopy view: %s\n", v.angioscopyMissing.c_str());
  // A view asked for by name must exist; the grid shows what there is.
  if ((mode == ViewMode::Volume || mode == ViewMode::Mpr) && !v.volumes)
    throw std::runtime_error(std::string("--view ") + viewModeName(mode) + ": " + v.volumesMissing);
  if (mode == ViewMode::Angioscopy && !v.angioscopy) throw std::runtime_error("--view angioscopy: " + v.angioscopyMissing);
  return v;
}

// A failure of the window's own device (the composer's, the panels', the volume views'): the
// viewer does not re-create that device, its swapchain, panels and views, so it stops, naming
// it; the fused view's live session has a device of its own and is not what failed.
[[noreturn]] void stopOnWindowDevice(const std::string& what) {
  throw std::runtime_error("the window's Vulkan device failed (" + what +
                           "): the viewer stops (it does not re-create the window's device, swapchain and panels; "
                           "the fused view's live session runs on a device of its own)");
}

bool presentOrStop(FrameComposer& composer, const std::vector<ViewBlit>& blits, bool screenshot) {
  try {
    Result<bool> presented = composer.present(blits, screenshot);
    if (!presented.ok()) stopOnWindowDevice(presented.error().message);
    return presented.value();
  } catch (const vk::VulkanError& e) {
    stopOnWindowDevice(e.what());
  }
}

ViewBlit blitOf(const render::RenderTarget* t, const Rect& cell) {
  if (!t) return {};
  return {t->image().handle(), VK_IMAGE_LAYOUT_GENERAL, render::kRenderTargetFormat, t->width(), t->height(), cell};
}

}  // namespace

int runViewer(const ViewerArgs& a) {
  const ViewMode startMode = valueOrThrow(viewModeFromName(a.view));
  // A bad scene is refused before any window opens.
  std::unique_ptr<ViewerSource> sceneSource;
  if (!a.scene.empty()) sceneSource = valueOrThrow(ViewerSource::fromScene(a.scene));
  const int windowWidth = a.width + kPanelWidthPx, windowHeight = std::max(a.height, kMinWindowHeightPx);
  auto window = valueOrThrow(platform::Window::create("angiofuse", windowWidth, windowHeight));
  vk::ContextOptions co;
  co.validation = a.validation;
  co.instanceExtensions = platform::Window::requiredInstanceExtensions();
  co.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  auto ctx = valueOrThrow(vk::Context::create(co));
  const VkSurfaceKHR surface = valueOrThrow(window->createSurface(ctx->instance()));
  struct SurfaceRelease {  // the surface goes before the instance, whatever ends runViewer()
    platform::Window& w;
    ~SurfaceRelease() { w.destroySurface(); }
  } surfaceRelease{*window};
  std::unique_ptr<ViewerSource> source =
      sceneSource ? std::move(sceneSource) : valueOrThrow(ViewerSource::phantom(*ctx, a.size, a.width, a.height, a.fps));
  // Testing: the faults of this run; before the views, whose live session calls its injector.
  const std::unique_ptr<ViewerFaults> faults = valueOrThrow(ViewerFaults::create(a.faults, source->fused()));
  LiveSession::keepFrameMemoryMapped();
  FusedSessionOptions fusedOptions;
  fusedOptions.validation = a.validation;
  if (faults->sessionFaults()) fusedOptions.rebuildHook = faults->injector().hook();
  fusedOptions.layers = valueOrThrow(faults->layerSource(source->fused()));
  Views views = makeViews(*ctx, *source, startMode, std::move(fusedOptions));
  // Declared after the views and their images, so that whatever ends runViewer(), the composer
  // goes first and its destructor waits for the last frame that blitted them (also when a
  // failed wait left that frame pending), then the panels, then the swapchain.
  auto swapchain = valueOrThrow(vk::Swapchain::create(*ctx, surface, uint32_t(windowWidth), uint32_t(windowHeight)));
  auto overlay = valueOrThrow(platform::ImGuiLayer::create(*window, *ctx, *swapchain));
  FrameComposer composer(*ctx, *swapchain, *overlay);

  PanelState panel;
  panel.mode = startMode;
  // The patient-motion check of the fused view, in the time each frame period leaves.
  std::unique_ptr<MotionSchedule> motion;
  if (a.motionCheckPeriodS > 0.0)
    if (const std::optional<Volume> registered = views.fused->registeredVolume())
      motion = valueOrThrow(MotionSchedule::create(*ctx, *registered, a.motionCheckPeriodS, {}));
  PanelTargets targets{views.fused.get(), views.volumes.get(), views.angioscopy.get(), nullptr, source->describe(),
                       ctx->deviceName()};
  targets.live = &views.fused->status();
  FrameTimings timings;
  targets.timings = &timings;
  if (motion) targets.motion = &motion->verdict();
  ViewerStats stats;
  int rendered = 0;
  const auto start = std::chrono::steady_clock::now();
  auto lastFrame = start;
  // Runs with faults are paced: frame n at n / fps of the fluoroscopy, as the feed brings them,
  // so that the gaps and recovery times are real time; they go on after --frames (at most 20 s)
  // until every fault was injected and the fused view is back from the last. The stream starts
  // after the first frame, the window's warm-up (its panels' first frame uploads the font and
  // builds their pipeline), as the trace tool's stream starts once the session is up.
  const bool paced = faults->sessionFaults();
  const double fps = source->fused().fluoroFps;
  ViewerLiveLog live(fps);
  std::optional<Image> lastShot;
  std::vector<std::pair<std::string, Image>> faultShots;
  const int maxFrames = a.frames + (paced ? int(20.0 * fps) : 0);
  auto running = [&] {
    if (a.frames == 0) return true;
    if (rendered < a.frames) return true;
    return paced && rendered < maxFrames && !faults->done(*views.fused);
  };
  int dragView = -1;  // the view a drag started in keeps it until the button is released
  int dragRuler = -1, dragEnd = 0;  // the ruler end being dragged (-1: none)
  while (!window->shouldClose() && running()) {
    const bool warmUp = rendered == 0;
    const double dueMs = double(rendered - 1) * 1000.0 / fps;
    if (paced && !warmUp) std::this_thread::sleep_until(live.start() + std::chrono::duration_cast<LiveClock::duration>(
                                                                std::chrono::duration<double, std::milli>(dueMs)));
    composer.waitForPreviousFrame();
    const auto frameStart = std::chrono::steady_clock::now();
    const double dt = a.frames > 0 ? 1.0 / 30.0 : std::chrono::duration<double>(frameStart - lastFrame).count();
    lastFrame = frameStart;
    platform::InputEvents raw = window->poll();
    if (overlay->wantsKeyboard()) raw.resetView = raw.togglePause = false;  // the keys are typed into a panel
    overlay->newFrame();
    drawPanels(panel, targets, float(a.width), float(windowHeight));
    const std::vector<ViewCell> cells = layoutViews(panel.mode, a.width, a.height);

    // Input goes to one view: the scripted input to the fused view (or the single view shown),
    // the pointer's to the view the drag started in (none while a panel has the pointer).
    const ImGuiIO& io = ImGui::GetIO();
    int target = -1;
    platform::InputEvents input = raw;
    if (a.frames > 0) {
      input = a.still ? platform::InputEvents{} : scripted(rendered, a.frames);
      target = 0;
    } else if (!overlay->wantsMouse()) {
      if (!raw.dragging || dragView >= int(cells.size())) dragView = -1;
      for (size_t i = 0; i < cells.size(); ++i)
        if (cells[i].rect.contains(io.MousePos.x, io.MousePos.y)) target = int(i);
      if (dragView >= 0) target = dragView;  // even when the pointer has left its cell
      else if (raw.dragging) dragView = target;
    }
    auto inputFor = [&](size_t i) {
      platform::InputEvents e;
      e.resetView = raw.resetView;
      e.togglePause = raw.togglePause;
      if (int(i) == target) {
        e.dragX = input.dragX, e.dragY = input.dragY, e.scroll = input.scroll, e.dragging = input.dragging;
        if (a.frames > 0) e.resetView = input.resetView, e.togglePause = input.togglePause;
      }
      return e;
    };
    // Ruler mode: a click picks a point (two make a ruler) or grabs a ruler end, a drag moves it.
    if (!ImGui::IsMouseDown(0)) dragRuler = -1;
    if (a.frames == 0 && panel.rulerMode && views.angioscopy && !overlay->wantsMouse())
      for (const ViewCell& c : cells) {
        if (c.kind != ViewKind::Angioscopy || !c.rect.contains(io.MousePos.x, io.MousePos.y)) continue;
        const Vec2 pixel(io.MousePos.x - c.rect.x - 0.5, io.MousePos.y - c.rect.y - 0.5);
        Status s;
        if (ImGui::IsMouseClicked(0)) {
          const auto grabbed = views.angioscopy->rulerEndAt(pixel, 6.0);
          dragRuler = grabbed ? int(grabbed->first) : -1;
          dragEnd = grabbed ? grabbed->second : 0;
          if (!grabbed) s = views.angioscopy->addRulerPoint(pixel);
        } else if (dragRuler >= 0 && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
          s = views.angioscopy->dragRulerEnd(size_t(dragRuler), dragEnd, pixel);
        }
        if (!s.ok()) panel.message = s.error().message;
      }

    // --frames runs take every iteration as a new fluoroscopy frame (session time in the middle
    // of frame `rendered`, so that rounding cannot repeat a frame index).
    const double seconds = a.frames > 0 ? (double(rendered) + 0.5) / source->fused().fluoroFps : millisecondsSince(start) / 1000.0;
    std::vector<ViewBlit> blits;
    bool anyRendered = false, delivered = false;
    faults->beforeFrame(rendered, *views.fused, live);
    for (size_t i = 0; i < cells.size(); ++i) {
      const ViewCell& c = cells[i];
      platform::InputEvents e = inputFor(i);
      if (panel.rulerMode && c.kind == ViewKind::Angioscopy) e.dragX = e.dragY = 0.0;  // clicks pick instead
      const auto t0 = std::chrono::steady_clock::now();
      std::string category;
      bool drew = false;
      if (c.kind == ViewKind::Fused) {
        const double startedMs = live.msNow();
        category = valueOrThrow(views.fused->step(e, seconds));
        drew = delivered = !category.empty();
        if (drew && !warmUp) live.onDelivered(dueMs, startedMs, views.fused->status());
        blits.push_back(views.fused->blit(c.rect));
      } else if (c.kind == ViewKind::Volume && views.volumes) {
        bool moving = false;
        drew = valueOrThrow(views.volumes->renderVolume(e, c.rect.width, c.rect.height, moving));
        if (drew) category = moving ? "moving" : "still";
        blits.push_back(blitOf(views.volumes->vrTarget(), c.rect));
      } else if (c.kind == ViewKind::Mpr && views.volumes) {
        drew = valueOrThrow(views.volumes->renderMpr(e, c.rect.width, c.rect.height));
        blits.push_back(blitOf(views.volumes->mprTarget(), c.rect));
      } else if (c.kind == ViewKind::Angioscopy && views.angioscopy) {
        bool moving = false;
        drew = valueOrThrow(views.angioscopy->render(e, dt, c.rect.width, c.rect.height, moving));
        if (drew) category = moving ? "moving" : "still";
        blits.push_back(blitOf(views.angioscopy->target(), c.rect));
      }
      if (drew) {
        const double ms = millisecondsSince(t0);
        timings.add(viewName(c.kind), ms);
        stats.addView(viewName(c.kind), category, ms);
        anyRendered = true;
      }
    }
    if (a.frames > 1 && !a.still && views.angioscopy && panel.mode == ViewMode::Angioscopy) {
      // Scripted: a fly-through along the nearest centreline from the middle of the run, then a
      // ruler (two picks across the middle row of the view) and its second end dragged.
      const Rect r = cells[0].rect;
      if (rendered == a.frames / 2) throwIfError(views.angioscopy->startFlyThrough());  // and fly to the end
      if (rendered == a.frames - 2) {
        throwIfError(views.angioscopy->addRulerPoint(Vec2(0.25 * r.width, 0.5 * r.height)));
        throwIfError(views.angioscopy->addRulerPoint(Vec2(0.75 * r.width, 0.5 * r.height)));
      } else if (rendered == a.frames - 1) {
        throwIfError(views.angioscopy->dragRulerEnd(0, 1, Vec2(0.7 * r.width, 0.6 * r.height)));
      }
    }
    // The stripes mark an overlay whose registration is unconfirmed: not a live-only frame (no overlay).
    const bool stripes = views.fused->registrationUnconfirmed() && views.fused->status().path == LivePath::Fused;
    drawViewOverlay(cells, {panel.mode == ViewMode::Grid, stripes, views.volumes.get(), views.angioscopy.get()});
    // The last frame of a --frames run (in a fault run that went on after --frames, any of those).
    const bool finalFrame = a.frames > 0 && rendered + 1 >= a.frames;
    const std::string milestone = delivered && !a.faults.outDir.empty() ? live.milestone() : "";
    const auto t1 = std::chrono::steady_clock::now();
    faults->beforePresent(rendered);
    const bool shot = (finalFrame && !a.screenshot.empty()) || !milestone.empty();
    const bool shown = presentOrStop(composer, blits, shot);
    const double composeMs = millisecondsSince(t1);
    timings.add("compose + present", composeMs);
    if (!shown) continue;
    if (delivered && !warmUp) live.onPresented();
    if (warmUp) live.restart();
    if (shot) {  // written after the run: a PNG takes longer than a frame period
      Image window = valueOrThrow(composer.screenshot());
      if (!milestone.empty()) faultShots.emplace_back(a.faults.outDir + "/fault_" + milestone + ".png", window);
      if (finalFrame) lastShot = std::move(window);
    }
    stats.addFrame(composeMs, millisecondsSince(frameStart));
    if (motion && views.fused->currentFluoro()) {
      const double budgetMs = 1000.0 / source->fused().fluoroFps - millisecondsSince(frameStart) - 4.0;
      // The pose the frames were taken at (the viewer's fluoroscopy is a recorded or simulated
      // stream at the source's pose; turning the view's C-arm does not retake it).
      throwIfError(motion->offer(*views.fused->currentFluoro(), source->fused().pose, seconds));
      valueOrThrow(motion->runIdle(budgetMs));
    }
    ++rendered;
    if (rendered % 30 == 0) {
      char title[160];
      std::snprintf(title, sizeof title, "angiofuse  %s  LAO/RAO %.1f  CRA/CAU %.1f", viewModeName(panel.mode),
                    views.fused->pose().primaryDeg, views.fused->pose().secondaryDeg);
      window->setTitle(title);
    }
    if (a.frames == 0 && !anyRendered) std::this_thread::sleep_for(std::chrono::milliseconds(4));  // nothing new
  }
  if (!a.screenshot.empty()) {
    if (!lastShot) throw std::runtime_error("--screenshot: the last frame was not shown (the swapchain was out of date)");
    writeScreenshot(*lastShot, a.screenshot);
  }
  for (const auto& [path, image] : faultShots) writeScreenshot(image, path);
  if (!a.faults.outDir.empty()) throwIfError(live.writeCsv(a.faults.outDir + "/live.csv"));
  composer.waitForPreviousFrame();
  const auto counts = ctx->validationCounts();
  if (counts.errors + counts.warnings > 0)
    throw std::runtime_error("the validation layer reported " + std::to_string(counts.errors) + " errors and " +
                             std::to_string(counts.warnings) + " warnings");
  SummaryInputs si{a, panel.mode, layoutViews(panel.mode, a.width, a.height), windowWidth, windowHeight, ctx->deviceName(),
                   views.fused.get(), views.volumes.get(), views.angioscopy.get(), motion.get()};
  nlohmann::json summary = viewerSummary(stats, si);
  const bool ok = addLiveSummary(summary, live, *views.fused, *faults, source->fused(), rendered - 1);
  std::printf("%s\n", summary.dump(2).c_str());
  return ok ? 0 : 3;
}

}  // namespace af::app

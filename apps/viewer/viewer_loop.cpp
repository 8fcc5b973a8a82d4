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
#include "apps/viewer/window_keeper.h"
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

// Whether an error from a view on the window's device is that device failing (a VkResult
// named in it: lost, out of memory) rather than a problem of the view's input.
bool isDeviceFailure(const std::string& message) { return vk::resultNamedIn(message) != VK_SUCCESS; }

}  // namespace

int runViewer(const ViewerArgs& a) {
  const ViewMode startMode = valueOrThrow(viewModeFromName(a.view));
  // A bad scene is refused before any window opens.
  std::unique_ptr<ViewerSource> sceneSource;
  if (!a.scene.empty()) sceneSource = valueOrThrow(ViewerSource::fromScene(a.scene));
  const int windowWidth = a.width + kPanelWidthPx, windowHeight = std::max(a.height, kMinWindowHeightPx);
  auto window = valueOrThrow(platform::Window::create("angiofuse", windowWidth, windowHeight));
  WindowDeviceRequest request;
  request.validation = a.validation;
  request.width = windowWidth;
  request.height = windowHeight;
  // The window's device first: the phantom source is simulated on it; its views follow.
  std::unique_ptr<WindowDevice> firstDevice = valueOrThrow(WindowDevice::create(*window, request));
  std::unique_ptr<ViewerSource> source =
      sceneSource ? std::move(sceneSource) : valueOrThrow(ViewerSource::phantom(firstDevice->ctx(), a.size, a.width, a.height, a.fps));
  // Testing: the faults of this run; before the views, whose live session calls its injector.
  const std::unique_ptr<ViewerFaults> faults = valueOrThrow(ViewerFaults::create(a.faults, source->fused()));
  LiveSession::keepFrameMemoryMapped();
  FusedSessionOptions fusedOptions;
  fusedOptions.validation = a.validation;
  if (faults->sessionFaults()) fusedOptions.rebuildHook = faults->injector().hook();
  fusedOptions.layers = valueOrThrow(faults->layerSource(source->fused()));
  std::unique_ptr<ViewerSession> fused = valueOrThrow(ViewerSession::create(firstDevice->ctx(), source->fused(), std::move(fusedOptions)));
  // The patient-motion check of the fused view, in the time each frame period leaves.
  std::optional<Volume> registered;
  if (a.motionCheckPeriodS > 0.0) registered = fused->registeredVolume();
  request.volume = &source->volume();
  request.registeredVolume = registered ? &*registered : nullptr;
  request.motionCheckPeriodS = a.motionCheckPeriodS;
  throwIfError(firstDevice->buildViews(request));
  if (!firstDevice->volumesMissing().empty())
    std::fprintf(stderr, "angiofuse-viewer: no volume views: %s\n", firstDevice->volumesMissing().c_str());
  if (!firstDevice->angioscopyMissing().empty())
    std::fprintf(stderr, "angiofuse-viewer: no angioscopy view: %s\n", firstDevice->angioscopyMissing().c_str());
  // A view asked for by name must exist; the grid shows what there is.
  if ((startMode == ViewMode::Volume || startMode == ViewMode::Mpr) && !firstDevice->volumes())
    throw std::runtime_error(std::string("--view ") + viewModeName(startMode) + ": " + firstDevice->volumesMissing());
  if (startMode == ViewMode::Angioscopy && !firstDevice->angioscopy())
    throw std::runtime_error("--view angioscopy: " + firstDevice->angioscopyMissing());
  request.volumesRequired = firstDevice->volumes() != nullptr;
  request.angioscopyRequired = firstDevice->angioscopy() != nullptr;
  auto overlay = valueOrThrow(platform::ImGuiLayer::create(*window));
  throwIfError(firstDevice->attachPanels(*overlay));

  // When the window's device fails, the keeper draws the live image without it and takes over
  // the device its recovery rebuilds beside the frames (window_keeper.h).
  WindowRecovery::Options recoveryOptions;
  if (!a.faults.window.empty()) {
    recoveryOptions.injectedFailures = a.faults.recoveryFaults;
    recoveryOptions.injectedResult = faults->windowResult();
  }
  const std::string deviceName = firstDevice->ctx().deviceName();
  WindowKeeper keeper(*window, *overlay, *fused, std::move(firstDevice), request, recoveryOptions);

  PanelState panel;
  panel.mode = startMode;
  PanelTargets targets{fused.get(), nullptr, nullptr, nullptr, source->describe(), deviceName};
  targets.live = &fused->status();
  FrameTimings timings;
  targets.timings = &timings;
  bool recoveredShotDue = false;  // the first frame composed on a rebuilt device is kept (--fault-out)

  ViewerStats stats;
  int rendered = 0;
  const auto start = std::chrono::steady_clock::now();
  auto lastFrame = start;
  // Runs with faults are paced: frame n at n / fps of the fluoroscopy, as the feed brings them,
  // so that the gaps and recovery times are real time; they go on after --frames (at most 20 s)
  // until every fault was injected and the fused view (and the window's device) is back from
  // the last. The stream starts after the first frame, the window's warm-up (its panels' first
  // frame uploads the font and builds their pipeline), as the trace tool's stream starts once
  // the session is up.
  const bool paced = faults->sessionFaults() || faults->windowFault();
  const double fps = source->fused().fluoroFps;
  ViewerLiveLog live(fps);
  std::optional<Image> lastShot;
  std::vector<std::pair<std::string, Image>> faultShots;
  const int maxFrames = a.frames + (paced ? int(20.0 * fps) : 0);
  auto running = [&] {
    if (a.frames == 0) return true;
    if (rendered < a.frames) return true;
    return paced && rendered < maxFrames &&
           (!faults->done(*fused) || keeper.health().down() || (faults->windowFault() && keeper.health().outages.empty()));
  };
  int dragView = -1;  // the view a drag started in keeps it until the button is released
  int dragRuler = -1, dragEnd = 0;  // the ruler end being dragged (-1: none)
  while (!window->shouldClose() && running()) {
    const bool warmUp = rendered == 0;
    const double dueMs = double(rendered - 1) * 1000.0 / fps;
    if (paced && !warmUp) std::this_thread::sleep_until(live.start() + std::chrono::duration_cast<LiveClock::duration>(
                                                                std::chrono::duration<double, std::milli>(dueMs)));
    recoveredShotDue = keeper.adoptIfReady(rendered, layoutViews(panel.mode, a.width, a.height)) || recoveredShotDue;
    if (WindowDevice* d = keeper.device()) try {
        d->composer().waitForPreviousFrame();
      } catch (const vk::VulkanError& e) {
        keeper.fail(e.what(), rendered, layoutViews(panel.mode, a.width, a.height));
      }
    WindowDevice* const device = keeper.device();  // this frame's (null: an outage)
    const bool windowUp = device != nullptr;
    VolumeViews* volumes = windowUp ? device->volumes() : nullptr;
    AngioscopyView* angioscopy = windowUp ? device->angioscopy() : nullptr;
    targets.volumes = volumes;
    targets.angioscopy = angioscopy;
    targets.motion = windowUp && device->motion() ? &device->motion()->verdict() : nullptr;
    const auto frameStart = std::chrono::steady_clock::now();
    const double dt = a.frames > 0 ? 1.0 / 30.0 : std::chrono::duration<double>(frameStart - lastFrame).count();
    lastFrame = frameStart;
    platform::InputEvents raw = window->poll();
    if (windowUp) {
      if (overlay->wantsKeyboard()) raw.resetView = raw.togglePause = false;  // the keys are typed into a panel
      overlay->newFrame();
      drawPanels(panel, targets, float(a.width), float(windowHeight));
    }
    const std::vector<ViewCell> cells = layoutViews(panel.mode, a.width, a.height);

    // Input goes to one view: the scripted input to the fused view (or the single view shown),
    // the pointer's to the view the drag started in (none while a panel has the pointer, nor
    // while the window has no device: the pointer's position comes through the panels).
    const ImGuiIO& io = ImGui::GetIO();
    int target = -1;
    platform::InputEvents input = raw;
    if (a.frames > 0) {
      input = a.still ? platform::InputEvents{} : scripted(rendered, a.frames);
      target = 0;
    } else if (windowUp && !overlay->wantsMouse()) {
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
    if (a.frames == 0 && panel.rulerMode && angioscopy && !overlay->wantsMouse())
      for (const ViewCell& c : cells) {
        if (c.kind != ViewKind::Angioscopy || !c.rect.contains(io.MousePos.x, io.MousePos.y)) continue;
        const Vec2 pixel(io.MousePos.x - c.rect.x - 0.5, io.MousePos.y - c.rect.y - 0.5);
        Status s;
        if (ImGui::IsMouseClicked(0)) {
          const auto grabbed = angioscopy->rulerEndAt(pixel, 6.0);
          dragRuler = grabbed ? int(grabbed->first) : -1;
          dragEnd = grabbed ? grabbed->second : 0;
          if (!grabbed) s = angioscopy->addRulerPoint(pixel);
        } else if (dragRuler >= 0 && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
          s = angioscopy->dragRulerEnd(size_t(dragRuler), dragEnd, pixel);
        }
        if (!s.ok()) panel.message = s.error().message;
      }

    // --frames runs take every iteration as a new fluoroscopy frame (session time in the middle
    // of frame `rendered`, so that rounding cannot repeat a frame index).
    const double seconds = a.frames > 0 ? (double(rendered) + 0.5) / source->fused().fluoroFps : millisecondsSince(start) / 1000.0;
    std::vector<ViewBlit> blits;
    bool anyRendered = false, delivered = false;
    std::string viewFailure;  // a view on the window's device found the device failing
    faults->beforeFrame(rendered, *fused, live);
    for (size_t i = 0; i < cells.size(); ++i) {
      const ViewCell& c = cells[i];
      platform::InputEvents e = inputFor(i);
      if (panel.rulerMode && c.kind == ViewKind::Angioscopy) e.dragX = e.dragY = 0.0;  // clicks pick instead
      const auto t0 = std::chrono::steady_clock::now();
      std::string category;
      bool drew = false;
      // A view's own failure ends the viewer with its message; the device's failing goes to recovery.
      auto viewResult = [&](Result<bool> r) {
        if (r.ok()) return r.value();
        if (!isDeviceFailure(r.error().message)) throw std::runtime_error(r.error().message);
        viewFailure = r.error().message;
        return false;
      };
      if (c.kind == ViewKind::Fused) {
        const double startedMs = live.msNow();
        category = valueOrThrow(fused->step(e, seconds));
        drew = delivered = !category.empty();
        if (drew && !warmUp) live.onDelivered(dueMs, startedMs, fused->status());
        blits.push_back(fused->blit(c.rect));
      } else if (!viewFailure.empty()) {
        continue;
      } else if (c.kind == ViewKind::Volume && volumes) {
        bool moving = false;
        drew = viewResult(volumes->renderVolume(e, c.rect.width, c.rect.height, moving));
        if (drew) category = moving ? "moving" : "still";
        blits.push_back(viewBlitOf(volumes->vrTarget(), c.rect));
      } else if (c.kind == ViewKind::Mpr && volumes) {
        drew = viewResult(volumes->renderMpr(e, c.rect.width, c.rect.height));
        blits.push_back(viewBlitOf(volumes->mprTarget(), c.rect));
      } else if (c.kind == ViewKind::Angioscopy && angioscopy) {
        bool moving = false;
        drew = viewResult(angioscopy->render(e, dt, c.rect.width, c.rect.height, moving));
        if (drew) category = moving ? "moving" : "still";
        blits.push_back(viewBlitOf(angioscopy->target(), c.rect));
      }
      if (drew) {
        const double ms = millisecondsSince(t0);
        timings.add(viewName(c.kind), ms);
        stats.addView(viewName(c.kind), category, ms);
        anyRendered = true;
      }
    }
    if (windowUp && viewFailure.empty() && a.frames > 1 && !a.still && angioscopy && panel.mode == ViewMode::Angioscopy) {
      // Scripted: a fly-through along the nearest centreline from the middle of the run, then a
      // ruler (two picks across the middle row of the view) and its second end dragged.
      const Rect r = cells[0].rect;
      if (rendered == a.frames / 2) throwIfError(angioscopy->startFlyThrough());  // and fly to the end
      if (rendered == a.frames - 2) {
        throwIfError(angioscopy->addRulerPoint(Vec2(0.25 * r.width, 0.5 * r.height)));
        throwIfError(angioscopy->addRulerPoint(Vec2(0.75 * r.width, 0.5 * r.height)));
      } else if (rendered == a.frames - 1) {
        throwIfError(angioscopy->dragRulerEnd(0, 1, Vec2(0.7 * r.width, 0.6 * r.height)));
      }
    }
    // The last frame of a --frames run (in a fault run that went on after --frames, any of those).
    const bool finalFrame = a.frames > 0 && rendered + 1 >= a.frames;
    const std::string milestone = delivered && !a.faults.outDir.empty() ? live.milestone() : "";
    const auto t1 = std::chrono::steady_clock::now();
    bool shown = false;
    if (windowUp && viewFailure.empty()) {
      // The stripes mark an overlay whose registration is unconfirmed: not a live-only frame (no overlay).
      const bool stripes = fused->registrationUnconfirmed() && fused->status().path == LivePath::Fused;
      drawViewOverlay(cells, {panel.mode == ViewMode::Grid, stripes, volumes, angioscopy});
      faults->beforePresent(rendered);
      const bool shot = (finalFrame && !a.screenshot.empty()) || !milestone.empty() || recoveredShotDue;
      std::string failure;
      try {
        Result<bool> presented = device->composer().present(blits, shot);
        if (presented.ok()) shown = presented.value();
        else failure = presented.error().message;
      } catch (const vk::VulkanError& e) {
        failure = e.what();
      }
      if (!failure.empty()) {
        keeper.fail(failure, rendered, cells);
      } else if (shown && shot) {  // written after the run: a PNG takes longer than a frame period
        Result<Image> screen = device->composer().screenshot();
        if (!screen.ok()) {
          keeper.fail(screen.error().message, rendered, cells);
        } else {
          if (!milestone.empty()) faultShots.emplace_back(a.faults.outDir + "/fault_" + milestone + ".png", screen.value());
          if (recoveredShotDue && !a.faults.outDir.empty())
            faultShots.emplace_back(a.faults.outDir + "/fault_window_recovered.png", screen.value());
          if (finalFrame) lastShot = std::move(screen).value();
        }
      }
      recoveredShotDue = recoveredShotDue && !shown;
    } else if (windowUp) {
      keeper.fail(viewFailure, rendered, cells);
    }
    if (!keeper.device()) {
      // No window device: the live image drawn by the CPU into its cell, the banner where the
      // panels were; screenshots of it are what the window system shows (read back).
      const WindowHealth::Outage& outage = keeper.health().outages.back();
      const bool shotDue = (outage.framesDrawnByCpu == 0 && !a.faults.outDir.empty()) || (finalFrame && !a.screenshot.empty());
      Image onScreen;
      shown = keeper.drawWithoutDevice(windowWidth, windowHeight, a.width, cells, delivered, shotDue ? &onScreen : nullptr);
      if (!onScreen.pixels.empty()) {
        if (outage.framesDrawnByCpu == 1 && !a.faults.outDir.empty())
          faultShots.emplace_back(a.faults.outDir + "/fault_window_degraded.png", onScreen);
        if (finalFrame && !a.screenshot.empty()) lastShot = std::move(onScreen);
      }
    }
    const double composeMs = millisecondsSince(t1);
    timings.add("compose + present", composeMs);
    // A swapchain out of date shows nothing this iteration: it is redone. Without a device the
    // frame counts whether or not the CPU could draw it (the frames go on: the window system
    // may have no way to draw without Vulkan).
    if (!shown && keeper.device()) continue;
    if (shown && delivered && !warmUp) live.onPresented();
    if (warmUp) live.restart();
    stats.addFrame(composeMs, millisecondsSince(frameStart));
    MotionSchedule* motion = keeper.device() ? keeper.device()->motion() : nullptr;
    if (motion && fused->currentFluoro()) {
      const double budgetMs = 1000.0 / source->fused().fluoroFps - millisecondsSince(frameStart) - 4.0;
      // The pose the frames were taken at (the viewer's fluoroscopy is a recorded or simulated
      // stream at the source's pose; turning the view's C-arm does not retake it).
      throwIfError(motion->offer(*fused->currentFluoro(), source->fused().pose, seconds));
      valueOrThrow(motion->runIdle(budgetMs));
    }
    ++rendered;
    if (rendered % 30 == 0) {
      char title[160];
      std::snprintf(title, sizeof title, "angiofuse  %s  LAO/RAO %.1f  CRA/CAU %.1f", viewModeName(panel.mode),
                    fused->pose().primaryDeg, fused->pose().secondaryDeg);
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
  if (WindowDevice* d = keeper.device()) try {
      d->composer().waitForPreviousFrame();
    } catch (const vk::VulkanError& e) {
      keeper.fail(e.what(), rendered, {});
    }
  // Every device's messages: the window's (also a failed one's), the live session's.
  const auto counts = vk::Context::processValidationCounts();
  if (counts.errors + counts.warnings > 0)
    throw std::runtime_error("the validation layer reported " + std::to_string(counts.errors) + " errors and " +
                             std::to_string(counts.warnings) + " warnings");
  SummaryInputs si{a, panel.mode, layoutViews(panel.mode, a.width, a.height), windowWidth, windowHeight, deviceName,
                   fused.get(), keeper.device() ? keeper.device()->volumes() : nullptr,
                   keeper.device() ? keeper.device()->angioscopy() : nullptr, keeper.device() ? keeper.device()->motion() : nullptr};
  nlohmann::json summary = viewerSummary(stats, si);
  bool ok = addLiveSummary(summary, live, *fused, *faults, source->fused(), rendered - 1);
  ok = addWindowDeviceSummary(summary, keeper.health(), keeper.recovery().failures(), keeper.recovery().attempts(),
                              faults->windowFault()) && ok;
  std::printf("%s\n", summary.dump(2).c_str());
  return ok ? 0 : 3;
}

}  // namespace af::app

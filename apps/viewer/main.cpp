// angiofuse-viewer: one window showing the fused C-arm view, volume rendering, MPR and
// angioscopy, side by side (2 x 2) or one at a time, with panels (Dear ImGui) to drive them.
// The views are the same offscreen renderers as the headless commands; the final image is
// composed on the GPU (blits into the swapchain image, the panels over them) and never read
// back. The phantom session is shown unless --scene opens a scene file. The pointer drives
// the view under it (fused: drag turns the C-arm, the wheel moves the slab; volume: orbit and
// zoom; MPR: the cursor; angioscopy: turn and push); R resets, space pauses the fluoroscopy,
// Esc quits. --frames N renders N frames with scripted input in the middle (as if dragged,
// unless --still) and prints a JSON summary; --screenshot writes the last frame's window. The
// fused view runs through the live session (apps/session/live_session.h): it keeps showing the
// live frames whatever fails in the 3-D layers or their device (--inject-fault proves it).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <stdexcept>

#include "apps/cli/cli_values.h"
#include "apps/session/frame_helpers.h"
#include "apps/session/live_option_ranges.h"
#include "apps/viewer/viewer_loop.h"

using namespace af;

int main(int argc, char** argv) {
  CLI::App app{"angiofuse-viewer: fused C-arm view, volume rendering, MPR and angioscopy in one window"};
  app::ViewerArgs a;
  app.add_option("--scene", a.scene, "open this scene file (engine/scene/scene.h) instead of the phantom session");
  app.add_option("--view", a.view, "fused | volume | mpr | angioscopy | grid (all four, default)")
      ->check(CLI::IsMember({"fused", "volume", "mpr", "angioscopy", "grid"}));
  app.add_option("--size", a.size, "phantom size: small (128) or seed (256)")->check(CLI::IsMember({"small", "seed"}));
  app.add_option("--width", a.width, "width of the view area in pixels (and the phantom's detector)")
      ->check(af::app::inRange(af::app::kLiveViewPxRange));
  app.add_option("--height", a.height, "height of the view area in pixels (and the phantom's detector)")
      ->check(af::app::inRange(af::app::kLiveViewPxRange));
  app.add_option("--frames", a.frames, "render this many frames with scripted input, print a summary, exit")
      ->check(af::app::inRange(af::app::kViewerFramesRange));
  app.add_flag("--still", a.still, "--frames without the scripted input: every view stays at its start");
  app.add_option("--screenshot", a.screenshot, "with --frames: write the last frame's window to this PNG");
  app.add_option("--fps", a.fps, "the phantom's fluoroscopy frame rate")->check(CLI::IsMember({7.5, 15.0, 30.0}));
  app.add_flag("--validation", a.validation, "Khronos validation layer on; any message fails the run");
  app.add_option("--motion-check-period", a.motionCheckPeriodS,
                 "seconds between patient-motion checks of the fused view's frame (0: none; default 2)")
      ->check(af::app::inRange(af::app::kMotionCheckPeriodSRange));
  // Testing: faults injected into the running viewer (apps/viewer/viewer_faults.h).
  app::FaultInjectionOptions fault;
  fault.addTo(app, "of the fused view's frame at each fault (default 1)", true);
  app.add_option("--recovery-faults", a.faults.recoveryFaults,
                 "testing: rebuild attempts after each injected fault that fail as well (the back-off)")
      ->check(CLI::Range(0, 10));
  app.add_option("--inject-fault-frame", a.faults.firstFrame, "testing: frames before the first injected fault (default 15)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--frames-per-fault", a.faults.framesPerFault,
                 "testing: frames from one injected fault to the next (default 45)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--inject-window-fault", a.faults.window,
                 "testing: fail the window's own device at --inject-fault-frame (the viewer stops with the failure named)")
      ->check(CLI::IsMember({"device_lost", "out_of_device_memory", "out_of_host_memory"}));
  app.add_option("--fault-out", a.faults.outDir,
                 "testing: folder for the window screenshots of each fault's first degraded and first recovered frame "
                 "(and live.csv, every frame of the stream, and the layer files the load faults read)");
  af::app::refuseEmptyAndNonFiniteValues(app);
  try {
    app.parse(argc, argv);
    if (!a.screenshot.empty() && a.frames == 0) throw std::runtime_error("--screenshot needs --frames N");
    // --inject-fault-after alone injects the default kind (device_lost), as in the trace tool.
    if (app.count("--inject-fault") > 0 || app.count("--inject-fault-after") > 0) a.faults.session = fault.kinds;
    a.faults.vulkanCallsAfter = fault.after > 0 ? fault.after : 1;
    const bool anyFault = !a.faults.session.empty() || !a.faults.window.empty();
    for (const char* option : {"--recovery-faults", "--inject-fault-frame", "--frames-per-fault", "--fault-out"})
      if (!anyFault && app.count(option) > 0)
        throw std::runtime_error(std::string(option) + " applies only with --inject-fault or --inject-window-fault");
    if (anyFault && a.frames == 0) throw std::runtime_error("--inject-fault and --inject-window-fault need --frames N");
    if (!a.faults.session.empty() && a.view != "fused" && a.view != "grid")
      throw std::runtime_error("--inject-fault: the faults go into the fused view's session (--view fused or grid)");
    return app::runViewer(a);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "angiofuse-viewer: error: %s\n", e.what());
    return 1;
  }
}

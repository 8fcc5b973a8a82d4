// The trace tool's live run (--live, or any --inject-fault): the phantom session driven through
// app::LiveSession as a procedure would drive it, one fluoroscopy frame every 1/fps seconds
// (paced: each frame is handed over at its time, as the feed delivers it), with the injected
// faults one after the other. The layers come from files written at set-up (the vessel meshes
// as PLY, the CT as NIfTI), so a load failure is a real failed read. Reports live.json (the
// summary, also on stdout), live.csv (every frame) and, per fault, the first degraded and the
// first recovered frame as PNG.
//
// Before the stream and after it, the session renders a check frame (the fused view of the
// first fluoroscopy frame, filter restarted): the layers are back when the two agree. After the
// stream, a control stream of as many frames, paced alike, runs the CPU live-only processing
// alone (no Vulkan, no faults): its gaps are what this machine does to any paced stream.
//
// The patient-motion check (apps/session/motion_schedule.h) runs on its schedule beside the
// stream, on a device of its own and in the time left before each next frame is due (on a
// helper thread the frame thread waits for, so the faults injected into the frame thread stay
// the session's); its verdicts go into live.json under "motion_check".
#pragma once

#include <string>
#include <vector>

#include "apps/session/live_faults.h"
#include "apps/session/phantom_session.h"

namespace af::trace {

struct LiveRunOptions {
  std::string out;
  int width = 512, height = 512;
  double fps = 30.0;
  int movingFactor = 2;
  double movingSamplesPerVoxel = 1.0;
  int firstFaultFrame = 30;   // frames of the fused view before the first fault
  int framesPerFault = 60;    // frames from one fault to the next (and to the end)
  std::vector<app::InjectedFault> faults;
  std::vector<std::string> faultNames;
  int vulkanCallsAfter = 1;
  int recoveryFaults = 0;
  bool validation = false;
  app::LiveOnlyPath liveOnly = app::LiveOnlyPath::Auto;
  double motionCheckPeriodS = 2.0;  // 0: no motion check
};

// Returns 0 when every frame was delivered, every fault was followed by the fused view again, the
// check frames agree and the gaps met their criterion (live_run.cpp); 3 when the run ended but
// one of those failed. Throws on set-up errors.
int runLive(const LiveRunOptions& o, app::PhantomSession& s, const std::vector<Image>& fluoroFrames,
            const FluoroBlendSettings& blend);

}  // namespace af::trace

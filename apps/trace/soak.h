// The soak (issue 7): a long scripted session replayed as fast as the renderer goes, checking
// that memory stays flat and that frames much slower than their category's median are no more
// common than in a no-Vulkan control run right after it (issue 17: a shared VM stretches frames
// of any workload; soak_control.h).
//
// Script, in session time at the fluoroscopy rate, repeated every 20 s: the C-arm sweeps for
// 2 s (primary angle, a triangle wave of +-15 degrees about the start pose), one full-quality
// still frame, fluoroscopy-only frames to 10 s, the slab moves for 1 s (its centre oscillates
// +-8 mm along its normal), one still frame, fluoroscopy-only frames to 20 s. At 30 fps 30 minutes
// are 54,000 frames; the first cycle is the warm-up and is not judged.
//
// Back to back (the default) the frames follow each other as fast as the renderer goes; paced,
// each frame starts at its session time, as frames from the fluoroscopy feed do (a 30-minute
// soak then takes 30 minutes). Every frame is timed on the wall clock, which the criterion
// judges, and in the process's CPU time (all threads, lavapipe's included), which on a VM that
// accounts steal time leaves out the steal the hypervisor reports: a frame over 3x the median in
// wall time but not in CPU time was stretched by the machine, not by more work (the converse
// does not hold here: this VM also loses time it does not report, docs/RELIABILITY.md).
#pragma once

#include <string>
#include <vector>

#include "apps/session/phantom_session.h"
#include "render/fusion_renderer.h"

namespace af::trace {

struct SoakOptions {
  double minutes = 30.0;  // session time
  double fps = 30.0;
  int width = 512, height = 512;
  int movingFactor = 2;
  bool paced = false;  // start each frame at its session time instead of back to back
  std::string out;  // folder for soak.json, soak.csv, soak_frame_times.png
};

struct SoakRenderers {
  render::FusionRenderer* full = nullptr;
  render::FusionRenderer* reduced = nullptr;
};

// Returns 0 when memory grew at most 1% and, in every category, the share of judged frames over
// 3x the category's median exceeds the control's share over 3x its median by at most one
// percentage point; 3 when the session ran but a criterion failed; throws on a frame or output error.
int runSoak(const SoakOptions& o, app::PhantomSession& s, const std::vector<Image>& fluoroFrames,
            const SoakRenderers& r, const FluoroBlendSettings& blend);

}  // namespace af::trace

// The viewer's set-up and frame loop (main.cpp parses the options): the window, the Vulkan
// context with its swapchain and the panels, the source (phantom session or scene), the four
// views, and per frame: input to the view under the pointer (or the scripted input of --frames
// runs), the panels, each shown view rendered when it changed, the composed frame presented.
#pragma once

#include <string>

#include "apps/viewer/viewer_faults.h"

namespace af::app {

struct ViewerArgs {
  std::string scene, view = "grid", size = "small", screenshot;
  int width = 512, height = 512;
  int frames = 0;  // 0: until the window closes
  bool still = false;
  double fps = 15.0;
  bool validation = false;
  double motionCheckPeriodS = 2.0;  // the patient-motion check of the fused view (0: off)
  ViewerFaultOptions faults;  // testing (viewer_faults.h)
};

// Returns the exit code; throws std::runtime_error with the message for main to print.
int runViewer(const ViewerArgs& args);

}  // namespace af::app

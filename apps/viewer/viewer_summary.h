// The JSON summary of a --frames run: frame counts and times per view (the fused view's
// categories "moving", "still", "fluoro_only" also at the top level, as the trace tool reports
// them), the time to compose and present, where each view lies in the window, and each view's
// camera and settings at the end, and the fused view's live stream (and injected faults), so a test can render the same view with the headless
// commands and compare.
#pragma once

#include "apps/session/motion_schedule.h"

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/viewer/angioscopy_view.h"
#include "apps/viewer/live_log.h"
#include "apps/viewer/viewer_faults.h"
#include "apps/viewer/view_layout.h"
#include "apps/viewer/viewer_loop.h"
#include "apps/viewer/viewer_session.h"
#include "apps/viewer/volume_views.h"
#include "apps/viewer/window_device.h"

namespace af::app {

class ViewerStats {
 public:
  void addView(const std::string& view, const std::string& category, double ms);
  void addFrame(double composeMs, double frameMs);
  size_t frameCount() const { return frameMs_.size(); }
  friend nlohmann::json statsJson(const ViewerStats& s);

 private:
  std::map<std::string, std::vector<double>> viewMs_;
  std::map<std::string, std::map<std::string, std::vector<double>>> categoryMs_;  // view -> category
  std::vector<double> composeMs_, frameMs_;
};

struct SummaryInputs {
  const ViewerArgs& args;
  ViewMode mode;
  std::vector<ViewCell> cells;
  int windowWidth, windowHeight;
  std::string device;
  const ViewerSession* fused;
  const VolumeViews* volumes;
  const AngioscopyView* angioscopy;
  const MotionSchedule* motion;  // null: no motion check
};

nlohmann::json viewerSummary(const ViewerStats& stats, const SummaryInputs& in);

// The fused view's live stream in the summary ("live"): the stream's report (live_log.h), the
// session's state at the end; with faults injected into the session also the no-Vulkan control
// stream of as many frames and the criteria (as the trace tool's live run). Returns false when
// a fault run failed them: a fault not injected or not followed by the fused view again, or a
// presented frame without a newly delivered fused frame (`frames`: the stream's frames, all
// presented ones but the warm-up frame).
bool addLiveSummary(nlohmann::json& summary, const ViewerLiveLog& log, const ViewerSession& fused, const ViewerFaults& faults,
                    const FusedInputs& in, int frames);

// The window's own device in the summary ("window_device"): each outage (the frame whose
// composition failed, how long until a frame was composed on a new device, the frames drawn by
// the CPU meanwhile), the failures (the device's, then the failed rebuilds) and the rebuild
// attempts. Returns false when a window fault was injected and the device is not back, or
// never failed.
bool addWindowDeviceSummary(nlohmann::json& summary, const WindowHealth& health,
                            const std::vector<WindowFailure>& rebuildFailures, int attempts, bool faultInjected);

}  // namespace af::app

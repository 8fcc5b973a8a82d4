// A live stream's per-frame records and its report (the trace tool's live run, the viewer): the gaps between delivered frames, the
// frames in each state and path, and per injected fault the time to the degraded view, the
// time to the fused view again, the rebuild attempts and the failures the session reported.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/session/live_session.h"

namespace af::app {

struct LiveRecord {
  int index = 0;
  double dueMs = 0.0;        // when the frame came from the feed (session time)
  double deliveredMs = 0.0;  // when deliver() returned it
  double renderMs = 0.0;     // deliver()'s own duration
  LiveState state = LiveState::Full;
  LivePath path = LivePath::Fused;
  LiveFailure failure = LiveFailure::None;
  int attempt = 0;
  std::string text;
};

struct LiveFaultEvent {
  std::string kind;
  int frame = 0;             // the frame it was injected before
  double injectedMs = 0.0;
  size_t failuresBefore = 0; // the session's failure count when injected
};

// Gap statistics of a run: the largest time between two consecutive deliveries, and how many
// exceed `limitMs`.
struct GapStats {
  double maxMs = 0.0, p99Ms = 0.0;
  int over = 0;
  int maxAtFrame = -1;
};
GapStats gapStats(const std::vector<double>& deliveredMs, double limitMs);
// {"frames", "max_gap_ms", "gap_p99_ms", "gaps_over_limit"} of a stream of `frames` frames.
nlohmann::json gapStatsJson(const GapStats& g, size_t frames);

// The report of a run (everything but the check frames, which the caller adds).
nlohmann::json liveReportJson(const std::vector<LiveRecord>& records, const std::vector<LiveFaultEvent>& events,
                              const std::vector<LiveFailureRecord>& failures, LiveClock::time_point streamStart,
                              double fps);
Status writeLiveCsv(const std::vector<LiveRecord>& records, const std::string& path);

// The no-Vulkan control: `frames` frames paced at `fps` as the feed delivers them, each only the
// CPU live-only processing of the next of `fluoro`; its gaps are what this machine does to any
// paced stream (the gap criterion: no more gaps over two periods than the control's plus one).
GapStats controlStream(int frames, double fps, const std::vector<Image>& fluoro, const FluoroBlendSettings& blend);
// The gap criterion: `over` gaps over two frame periods are no more than the control's plus one
// (with none over the limit it is met outright).
bool gapsWithinControl(int over, const GapStats& control);

}  // namespace af::app

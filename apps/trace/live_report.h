// The live run's per-frame records and its report: the gaps between delivered frames, the
// frames in each state and path, and per injected fault the time to the degraded view, the
// time to the fused view again, the rebuild attempts and the failures the session reported.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/session/live_session.h"

namespace af::trace {

struct LiveRecord {
  int index = 0;
  double dueMs = 0.0;        // when the frame came from the feed (session time)
  double deliveredMs = 0.0;  // when deliver() returned it
  double renderMs = 0.0;     // deliver()'s own duration
  app::LiveState state = app::LiveState::Full;
  app::LivePath path = app::LivePath::Fused;
  app::LiveFailure failure = app::LiveFailure::None;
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

// The report of a run (everything but the check frames, which the caller adds).
nlohmann::json liveReportJson(const std::vector<LiveRecord>& records, const std::vector<LiveFaultEvent>& events,
                              const std::vector<app::LiveFailureRecord>& failures, app::LiveClock::time_point streamStart,
                              double fps);
Status writeLiveCsv(const std::vector<LiveRecord>& records, const std::string& path);

}  // namespace af::trace

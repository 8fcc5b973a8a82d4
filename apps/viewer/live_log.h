// The viewer's record of its live stream: every frame the fused view's live session delivered
// (when, how long deliver() took, its state and path) and when the window showing it was
// presented, and the faults injected into the session (testing). The summary's "live" object is
// the trace tool's live-run report (apps/session/live_report.h: gaps, frames per state and path,
// per fault the time to the degraded view and back, the failures reported) plus the gaps
// between presented frames.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/session/live_report.h"

namespace af::app {

class ViewerLiveLog {
 public:
  explicit ViewerLiveLog(double fps) : fps_(fps), start_(LiveClock::now()) {}

  double msNow() const { return std::chrono::duration<double, std::milli>(LiveClock::now() - start_).count(); }
  LiveClock::time_point start() const { return start_; }
  void restart() { start_ = LiveClock::now(); }  // before the first record: the stream starts now
  // A fault is injected into the next delivered frame; failuresBefore: the session's count now.
  void onFault(const std::string& kind, size_t failuresBefore);
  void onDelivered(double dueMs, double startedMs, const LiveStatus& status);
  void onPresented() { presentedMs_.push_back(msNow()); }
  size_t frames() const { return records_.size(); }
  size_t faults() const { return events_.size(); }

  // Which window screenshot the frame just delivered stands for: "<k>_<kind>_degraded" (the
  // first frame after fault k that is not the fused view), "<k>_<kind>_recovered" (the first
  // fused one after that), or "" (none).
  std::string milestone();
  nlohmann::json report(const std::vector<LiveFailureRecord>& failures) const;
  Status writeCsv(const std::string& path) const { return writeLiveCsv(records_, path); }

 private:
  double fps_;
  LiveClock::time_point start_;
  std::vector<LiveRecord> records_;
  std::vector<LiveFaultEvent> events_;
  std::vector<double> presentedMs_;
  std::vector<int> degradedSeen_, recoveredSeen_;
};

}  // namespace af::app

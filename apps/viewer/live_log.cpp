#include "apps/viewer/live_log.h"

namespace af::app {

void ViewerLiveLog::onFault(const std::string& kind, size_t failuresBefore) {
  events_.push_back({kind, int(records_.size()), msNow(), failuresBefore});
  degradedSeen_.push_back(0);
  recoveredSeen_.push_back(0);
}

void ViewerLiveLog::onDelivered(double dueMs, double startedMs, const LiveStatus& s) {
  const double now = msNow();
  records_.push_back({int(records_.size()), dueMs, now, now - startedMs, s.state, s.path, s.failure, s.attempt, s.text});
}

std::string ViewerLiveLog::milestone() {
  if (events_.empty() || records_.empty()) return "";
  const size_t k = events_.size() - 1;
  const bool fused = records_.back().path == LivePath::Fused;
  const std::string stem = std::to_string(k) + "_" + events_[k].kind;
  if (!fused && !degradedSeen_[k]++) return stem + "_degraded";
  if (fused && degradedSeen_[k] && !recoveredSeen_[k]++) return stem + "_recovered";
  return "";
}

nlohmann::json ViewerLiveLog::report(const std::vector<LiveFailureRecord>& failures) const {
  nlohmann::json j = liveReportJson(records_, events_, failures, start_, fps_);
  const GapStats p = gapStats(presentedMs_, 2000.0 / fps_);
  j["presented"] = gapStatsJson(p, presentedMs_.size());
  return j;
}

}  // namespace af::app

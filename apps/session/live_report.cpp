#include "apps/session/live_report.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <thread>

#include "apps/session/cpu_fluoro_path.h"
#include "apps/session/frame_helpers.h"
#include "io/output_file.h"

namespace af::app {

GapStats gapStats(const std::vector<double>& delivered, double limitMs) {
  GapStats g;
  std::vector<double> gaps;
  for (size_t i = 1; i < delivered.size(); ++i) {
    const double gap = delivered[i] - delivered[i - 1];
    gaps.push_back(gap);
    g.over += gap > limitMs;
    if (gap > g.maxMs) g.maxMs = gap, g.maxAtFrame = int(i);
  }
  g.p99Ms = percentiles(gaps).p99;
  return g;
}

namespace {

nlohmann::json renderTimes(const std::vector<const LiveRecord*>& frames) {
  std::map<std::string, std::vector<double>> byPath;
  for (const LiveRecord* r : frames) byPath[livePathName(r->path)].push_back(r->renderMs);
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [path, ms] : byPath) {
    const Percentiles p = percentiles(ms);
    j[path] = {{"frames", p.count}, {"p50_ms", p.p50}, {"p95_ms", p.p95}, {"max_ms", p.max}};
  }
  return j;
}

nlohmann::json counts(const std::vector<const LiveRecord*>& frames, bool byState) {
  nlohmann::json j = nlohmann::json::object();
  for (const LiveRecord* r : frames) {
    const std::string key = byState ? liveStateName(r->state) : livePathName(r->path);
    j[key] = j.value(key, 0) + 1;
  }
  return j;
}

double msSince(LiveClock::time_point start, LiveClock::time_point t) {
  return std::chrono::duration<double, std::milli>(t - start).count();
}

nlohmann::json eventJson(const std::vector<LiveRecord>& records, const LiveFaultEvent& e, size_t end,
                         const std::vector<LiveFailureRecord>& failures, size_t failuresEnd,
                         LiveClock::time_point streamStart, double periodMs) {
  size_t degraded = end, recovered = end;
  for (size_t i = size_t(e.frame); i < end; ++i) {
    const bool fused = records[i].path == LivePath::Fused;
    if (degraded == end && !fused) degraded = i;
    if (degraded != end && fused) {
      recovered = i;
      break;
    }
  }
  nlohmann::json j = {{"kind", e.kind}, {"frame", e.frame}, {"injected_ms", e.injectedMs},
                      {"degraded", degraded != end}, {"recovered", recovered != end}};
  if (degraded != end) {
    j["degraded_at_frame"] = degraded;
    j["time_to_degraded_ms"] = records[degraded].deliveredMs - e.injectedMs;
  }
  const size_t last = std::min(recovered == end ? end : recovered + 1, end);
  std::vector<const LiveRecord*> window;
  std::vector<double> delivered;
  if (e.frame > 0) delivered.push_back(records[size_t(e.frame) - 1].deliveredMs);
  int attempts = 0;
  for (size_t i = size_t(e.frame); i < last; ++i) {
    window.push_back(&records[i]);
    delivered.push_back(records[i].deliveredMs);
    attempts = std::max(attempts, records[i].attempt);
  }
  if (recovered != end) {
    j["recovered_at_frame"] = recovered;
    j["time_to_recovery_ms"] = records[recovered].deliveredMs - e.injectedMs;
  }
  const GapStats g = gapStats(delivered, 2.0 * periodMs);
  j["max_gap_ms"] = g.maxMs;
  j["gaps_over_2_periods"] = g.over;
  j["frames_by_state"] = counts(window, true);
  j["frames_by_path"] = counts(window, false);
  j["render_ms_by_path"] = renderTimes(window);
  j["rebuild_attempts"] = attempts;
  nlohmann::json reported = nlohmann::json::array();
  for (size_t i = e.failuresBefore; i < failuresEnd; ++i)
    reported.push_back({{"kind", liveFailureName(failures[i].kind)}, {"message", failures[i].message},
                        {"at_ms", msSince(streamStart, failures[i].at)}, {"during_recovery", failures[i].duringRecovery}});
  j["failures_reported"] = reported;
  if (degraded != end) j["banner_text"] = records[degraded].text;
  return j;
}

}  // namespace

nlohmann::json liveReportJson(const std::vector<LiveRecord>& records, const std::vector<LiveFaultEvent>& events,
                              const std::vector<LiveFailureRecord>& failures, LiveClock::time_point streamStart,
                              double fps) {
  const double periodMs = 1000.0 / fps;
  std::vector<double> delivered;
  std::vector<const LiveRecord*> all;
  for (const LiveRecord& r : records) delivered.push_back(r.deliveredMs), all.push_back(&r);
  const GapStats g = gapStats(delivered, 2.0 * periodMs);
  nlohmann::json faults = nlohmann::json::array();
  bool allRecovered = true;
  for (size_t k = 0; k < events.size(); ++k) {
    const size_t end = k + 1 < events.size() ? size_t(events[k + 1].frame) : records.size();
    const size_t failuresEnd = k + 1 < events.size() ? events[k + 1].failuresBefore : failures.size();
    faults.push_back(eventJson(records, events[k], end, failures, failuresEnd, streamStart, periodMs));
    allRecovered = allRecovered && faults.back()["recovered"].get<bool>();
  }
  return {{"frames", records.size()},
          {"fps", fps},
          {"frame_period_ms", periodMs},
          {"max_gap_ms", g.maxMs},
          {"max_gap_at_frame", g.maxAtFrame},
          {"gap_p99_ms", g.p99Ms},
          {"gap_limit_ms", 2.0 * periodMs},
          {"gaps_over_limit", g.over},
          {"frames_by_state", counts(all, true)},
          {"frames_by_path", counts(all, false)},
          {"render_ms_by_path", renderTimes(all)},
          {"faults", faults},
          {"all_recovered", allRecovered}};
}

nlohmann::json gapStatsJson(const GapStats& g, size_t frames) {
  return {{"frames", frames}, {"max_gap_ms", g.maxMs}, {"gap_p99_ms", g.p99Ms}, {"gaps_over_limit", g.over}};
}

bool gapsWithinControl(int over, const GapStats& control) { return over <= control.over + 1; }

Status writeLiveCsv(const std::vector<LiveRecord>& records, const std::string& path) {
  std::ostringstream out;
  out << "index,due_ms,delivered_ms,render_ms,state,path,failure,attempt\n";
  for (const LiveRecord& r : records)
    out << r.index << ',' << r.dueMs << ',' << r.deliveredMs << ',' << r.renderMs << ',' << liveStateName(r.state) << ','
        << livePathName(r.path) << ',' << liveFailureName(r.failure) << ',' << r.attempt << '\n';
  return io::writeFileAtomically(path, out.str());
}

GapStats controlStream(int frames, double fps, const std::vector<Image>& fluoro, const FluoroBlendSettings& blend) {
  CpuFluoroPath cpu;
  std::vector<double> delivered;
  double sink = 0.0;  // keeps the frames' processing from being optimised away
  const auto start = LiveClock::now();
  for (int n = 0; n < frames; ++n) {
    std::this_thread::sleep_until(start + std::chrono::duration_cast<LiveClock::duration>(std::chrono::duration<double>(n / fps)));
    sink += cpu.render(fluoro[size_t(n) % fluoro.size()], blend).pixels[0];
    delivered.push_back(msSince(start, LiveClock::now()));
  }
  GapStats g = gapStats(delivered, 2000.0 / fps);
  if (sink < 0.0) g.maxAtFrame = -2;  // never: frames are in [0, 1]
  return g;
}

}  // namespace af::app

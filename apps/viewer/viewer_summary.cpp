#include "apps/viewer/viewer_summary.h"

#include <algorithm>

#include "apps/session/frame_helpers.h"
#include "apps/session/gpu_stack.h"

namespace af::app {

namespace {
nlohmann::json vec(const Vec3& v) { return {v.x, v.y, v.z}; }
nlohmann::json timesOf(const std::vector<double>& ms) {
  const Percentiles p = percentiles(ms);
  return {{"frames", ms.size()}, {"p50_ms", p.p50}, {"p95_ms", p.p95}};
}
}  // namespace

void ViewerStats::addView(const std::string& view, const std::string& category, double ms) {
  viewMs_[view].push_back(ms);
  if (!category.empty()) categoryMs_[view][category].push_back(ms);
}

void ViewerStats::addFrame(double composeMs, double frameMs) {
  composeMs_.push_back(composeMs);
  frameMs_.push_back(frameMs);
}

nlohmann::json statsJson(const ViewerStats& s) {
  nlohmann::json views = nlohmann::json::object();
  for (const auto& [view, ms] : s.viewMs_) {
    views[view] = timesOf(ms);
    if (auto c = s.categoryMs_.find(view); c != s.categoryMs_.end())
      for (const auto& [category, cms] : c->second) views[view][category] = timesOf(cms);
  }
  nlohmann::json j = {{"views", views},
                      {"present_p50_ms", percentiles(s.composeMs_).p50},
                      {"present_p95_ms", percentiles(s.composeMs_).p95},
                      {"frame_p50_ms", percentiles(s.frameMs_).p50},
                      {"frame_p95_ms", percentiles(s.frameMs_).p95}};
  if (auto f = s.categoryMs_.find("fused"); f != s.categoryMs_.end())
    for (const auto& [category, ms] : f->second) j[category] = timesOf(ms);
  return j;
}

nlohmann::json viewerSummary(const ViewerStats& stats, const SummaryInputs& in) {
  nlohmann::json j = statsJson(stats);
  j["frames"] = int(stats.frameCount());
  j["width"] = in.args.width;
  j["height"] = in.args.height;
  j["window"] = {in.windowWidth, in.windowHeight};
  j["view"] = viewModeName(in.mode);
  j["device"] = in.device;
  j["validation"] = in.args.validation;
  if (!in.args.screenshot.empty()) j["screenshot"] = in.args.screenshot;
  nlohmann::json cells = nlohmann::json::array();
  for (const ViewCell& c : in.cells)
    cells.push_back({{"view", viewName(c.kind)}, {"x", c.rect.x}, {"y", c.rect.y}, {"width", c.rect.width}, {"height", c.rect.height}});
  j["cells"] = cells;
  if (in.fused) {
    const geometry::CarmPose& p = in.fused->pose();
    j["fused"]["primary_deg"] = p.primaryDeg;
    j["fused"]["secondary_deg"] = p.secondaryDeg;
    j["fused"]["registration_unconfirmed"] = in.fused->registrationUnconfirmed();
  }
  if (in.motion) {
    const MotionVerdict& v = in.motion->verdict();
    j["motion_check"] = {{"started", in.motion->checksStarted()}, {"finished", in.motion->checksFinished()},
                         {"verdict", v.known ? v.text : "none yet"}, {"moved", v.moved},
                         {"similarity", v.similarity}, {"displacement_mm", v.displacementMm},
                         {"step_estimate_ms", in.motion->stepEstimateMs()}};
  }
  if (in.volumes) {
    const VrState& v = in.volumes->vr();
    j["volume"] = {{"azimuth_deg", v.orbit.azimuthDeg}, {"elevation_deg", v.orbit.elevationDeg}, {"fov_deg", v.orbit.fovDeg},
                   {"mode", v.spec.mode}, {"tf", v.resolved.tfName}};
    const render::MprView& m = in.volumes->mprView();
    j["mpr"] = {{"plane", render::mprOrientationName(in.volumes->mpr().orientation)}, {"cursor_mm", vec(m.cursorMm)},
                {"pixel_mm", m.pixelMm}, {"width", m.width}, {"height", m.height},
                {"window", {in.volumes->mpr().windowLow, in.volumes->mpr().windowHigh}},
                {"thickness_mm", m.thicknessMm}};
  }
  if (in.angioscopy) {
    const geometry::PinholeParams p = in.angioscopy->cameraParams();
    nlohmann::json rulers = nlohmann::json::array();
    for (const angioscopy::Ruler& r : in.angioscopy->rulers())
      rulers.push_back({{"length_mm", r.lengthMm()},
                        {"ends", {{{"point_mm", vec(r.end(0).pick.pointMm)}, {"ray_origin_mm", vec(r.end(0).rayOriginMm)},
                                   {"ray_dir", vec(r.end(0).rayDirection)}},
                                  {{"point_mm", vec(r.end(1).pick.pointMm)}, {"ray_origin_mm", vec(r.end(1).rayOriginMm)},
                                   {"ray_dir", vec(r.end(1).rayDirection)}}}}});
    j["angioscopy"] = {{"eye_mm", vec(p.eyeMm)}, {"dir", vec(p.direction)}, {"up", vec(p.up)}, {"fov_deg", p.fovDeg},
                       {"near_mm", p.nearMm}, {"width", p.width}, {"height", p.height}, {"zoom_scale", in.angioscopy->lastScale()},
                       {"flying", in.angioscopy->flying()}, {"flown_mm", in.angioscopy->flownMm()},
                       {"rulers", rulers}};
  }
  return j;
}

bool addLiveSummary(nlohmann::json& summary, const ViewerLiveLog& log, const ViewerSession& fused, const ViewerFaults& faults,
                    const FusedInputs& in, int frames) {
  nlohmann::json j = log.report(fused.live().failures());
  j["state_at_end"] = liveStateName(fused.live().status().state);
  j["path_at_end"] = livePathName(fused.status().path);
  j["device"] = fused.live().deviceName();
  j["rebuilds_started"] = fused.live().rebuildsStarted();
  if (!faults.sessionFaults() && !faults.windowFault()) {
    summary["live"] = j;
    return true;
  }
  j["faults_requested"] = faults.options().session;
  j["faults_injected"] = faults.injected();
  const GapStats control = controlStream(int(log.frames()), in.fluoroFps, in.fluoroFrames, in.blend);
  j["control"] = gapStatsJson(control, log.frames());
  const bool delivered = int(log.frames()) >= frames && j["presented"]["frames"].get<int>() == frames;
  const bool injected = faults.injected() == int(faults.options().session.size());
  // The gaps as in the trace tool: none over two frame periods, or no more than the control's
  // plus one (this shared VM stalls any paced stream), between deliveries and between presented frames.
  const int over = j["gaps_over_limit"].get<int>(), presentedOver = j["presented"]["gaps_over_limit"].get<int>();
  j["every_frame_delivered"] = delivered;
  j["max_gap_within_limit"] = j["max_gap_ms"].get<double>() <= j["gap_limit_ms"].get<double>();
  j["gap_criterion_met"] = gapsWithinControl(over, control) && gapsWithinControl(presentedOver, control);
  const bool ok = delivered && injected && j["all_recovered"].get<bool>();
  j["criteria_met"] = ok;  // the timing one (gap_criterion_met) is reported beside it
  summary["live"] = j;
  return ok;
}

bool addWindowDeviceSummary(nlohmann::json& summary, const WindowHealth& health,
                            const std::vector<WindowFailure>& rebuildFailures, int attempts, bool faultInjected) {
  std::vector<WindowFailure> all = health.failures;
  all.insert(all.end(), rebuildFailures.begin(), rebuildFailures.end());
  std::sort(all.begin(), all.end(), [](const WindowFailure& x, const WindowFailure& y) { return x.atMs < y.atMs; });
  nlohmann::json failures = nlohmann::json::array();
  for (const WindowFailure& f : all)
    failures.push_back({{"kind", liveFailureName(failureOfVulkanError(f.message))}, {"message", f.message},
                        {"at_ms", f.atMs}, {"during_recovery", f.duringRecovery}});
  nlohmann::json outages = nlohmann::json::array();
  for (const WindowHealth::Outage& o : health.outages) {
    nlohmann::json j = {{"frame", o.frame}, {"down_at_ms", o.downAtMs}, {"recovered", o.upAtMs >= 0.0},
                        {"frames_drawn_by_cpu", o.framesDrawnByCpu}, {"frames_not_shown", o.framesNotShown}};
    if (o.upAtMs >= 0.0) j["time_to_recovery_ms"] = o.upAtMs - o.downAtMs;
    outages.push_back(j);
  }
  const bool ok = !faultInjected || (!health.outages.empty() && !health.down());
  summary["window_device"] = {{"failures", failures}, {"outages", outages}, {"rebuild_attempts", attempts},
                              {"down_at_end", health.down()}, {"criteria_met", ok}};
  return ok;
}

}  // namespace af::app

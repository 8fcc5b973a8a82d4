// angiofuse carm: the C-arm matrices for one pose and the detector pixels of world points.
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli/cli_values.h"
#include "commands.h"
#include "geometry/calibration_json.h"
#include "geometry/carm_geometry.h"
#include "geometry/carm_pose_json.h"

namespace af::app {
namespace {

using namespace af::geometry;

constexpr const char* kCarmHelp = R"(C-arm geometry (DESIGN.md convention, world = patient RAS mm).
At 0/0 the source is at iso - SOD*y and the detector centre at iso + (SID-SOD)*y, detector u = -x,
v = -z; the pose rotates this frame by Rz(primary) Rx(secondary) about the isocenter, then the
detector turns by --detector-rotation about the central ray. Prints one JSON object:
{"view", "projection", "points_px", "points_depth_mm", "pixel_from_world", "clip_from_world",
 "source_world", "detector_center_world", ...}; matrices are row-major 4x4, pixel (0, 0) is the
centre of the top-left pixel, the detector centre is ((W-1)/2, (H-1)/2).
--carm POSE.json gives every field at once (options given as well override it):
  {"primary_deg": 30, "secondary_deg": 20, "sid_mm": 1200, "sod_mm": 800,
   "detector_px": [1024, 1024], "pixel_mm": 0.3 (or [u, v]),
   optional: "detector_rotation_deg", "principal_point_offset_mm": [u, v],
   "table_offset_mm": [x, y, z], "isocenter_mm": [x, y, z], "clip_near_mm", "clip_far_mm",
   "calibration": "table.json" (relative to the pose file)})";

struct CarmOptions {
  std::string poseFile;
  double primaryDeg = 0, secondaryDeg = 0, detectorRotationDeg = 0, sidMm = 0, sodMm = 0;
  std::vector<int> detectorPx;
  std::vector<double> pixelMm;
  std::vector<double> principalOffsetMm, tableOffsetMm, isocenterMm;
  std::vector<double> pointsMm;  // flattened X Y Z triples
  std::string calibrationFile;
  std::string savePoseFile;
};

struct CarmCommand {
  CLI::App* cmd = nullptr;
  CarmOptions o;
  CLI::Option *carm, *primary, *secondary, *rotation, *sid, *sod, *detectorPx, *pixelMm, *principal, *table,
      *iso, *point, *calibration, *savePose;

  bool given(const CLI::Option* opt) const { return opt->count() > 0; }
  // A field's name in messages: the option when given, else the key in the pose file.
  std::string nameOf(const CLI::Option* opt, const char* key) const {
    if (given(opt) || o.poseFile.empty()) return opt->get_name();
    return std::string(key) + " in '" + o.poseFile + "'";
  }
  void run() const;
};

// x + 0.0 turns -0.0 into 0.0: signed zeros from exact cancellations are noise for readers.
double clean(double x) { return x + 0.0; }
nlohmann::json rows(const Mat4& m) {
  const RowMajor4 r = toRowMajor(m);
  nlohmann::json j = nlohmann::json::array();
  for (const auto& row : r) j.push_back({clean(row[0]), clean(row[1]), clean(row[2]), clean(row[3])});
  return j;
}
nlohmann::json vec(const Vec3& v) { return {clean(v.x), clean(v.y), clean(v.z)}; }
nlohmann::json vec(const Vec2& v) { return {clean(v.x), clean(v.y)}; }
std::string formatPoint(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "%.6g, %.6g, %.6g", p.x, p.y, p.z);
  return text;
}

void CarmCommand::run() const {
  CarmPose pose;
  std::string calibrationPath;
  if (given(carm)) {
    CarmPoseFile file = unwrap(loadCarmPoseFile(o.poseFile));
    pose = file.pose;
    calibrationPath = file.calibrationPath;
  } else {
    for (const CLI::Option* required : {primary, secondary, sid, sod, detectorPx, pixelMm})
      if (!given(required))
        throw CommandError("carm: missing " + required->get_name() + " (or give --carm POSE.json)");
  }
  if (given(primary)) pose.primaryDeg = o.primaryDeg;
  if (given(secondary)) pose.secondaryDeg = o.secondaryDeg;
  if (given(rotation)) pose.detectorRotationDeg = o.detectorRotationDeg;
  if (given(sid)) pose.sidMm = o.sidMm;
  if (given(sod)) pose.sodMm = o.sodMm;
  if (given(detectorPx)) {
    pose.detectorWidthPx = o.detectorPx.at(0);
    pose.detectorHeightPx = o.detectorPx.at(1);
  }
  if (given(pixelMm)) pose.pixelPitchMm = o.pixelMm.size() == 1 ? Vec2(o.pixelMm[0]) : Vec2(o.pixelMm[0], o.pixelMm[1]);
  if (given(principal)) pose.principalPointOffsetMm = Vec2(o.principalOffsetMm[0], o.principalOffsetMm[1]);
  if (given(table)) pose.tableOffsetMm = Vec3(o.tableOffsetMm[0], o.tableOffsetMm[1], o.tableOffsetMm[2]);
  if (given(iso)) pose.isocenterMm = Vec3(o.isocenterMm[0], o.isocenterMm[1], o.isocenterMm[2]);
  if (given(calibration)) calibrationPath = o.calibrationFile;

  // Keep the strings alive for the const char* field names.
  const std::string names[] = {nameOf(primary, "primary_deg"), nameOf(secondary, "secondary_deg"),
                               nameOf(rotation, "detector_rotation_deg"), nameOf(sid, "sid_mm"),
                               nameOf(sod, "sod_mm"), nameOf(detectorPx, "detector_px"),
                               nameOf(pixelMm, "pixel_mm"), nameOf(principal, "principal_point_offset_mm"),
                               nameOf(table, "table_offset_mm"), nameOf(iso, "isocenter_mm")};
  CarmPoseFieldNames fieldNames{names[0].c_str(), names[1].c_str(), names[2].c_str(), names[3].c_str(),
                                names[4].c_str(), names[5].c_str(), names[6].c_str(), names[7].c_str(),
                                names[8].c_str(), names[9].c_str()};
  const Status valid = validateCarmPose(pose, fieldNames);
  if (!valid.ok()) throw CommandError("carm: " + valid.error().message);

  std::optional<CalibrationTable> table;
  if (!calibrationPath.empty()) {
    auto loaded = loadCalibration(calibrationPath);
    if (!loaded.ok()) throw CommandError("carm: " + std::string(given(calibration) ? "--calibration: " : "") + loaded.error().message);
    table = std::move(loaded).value();
  }
  auto computed = computeCarmGeometry(pose, table ? &*table : nullptr);
  if (!computed.ok())
    throw CommandError("carm: " + std::string(table ? "with calibration '" + calibrationPath + "': " : "") +
                       computed.error().message);
  const CarmGeometry& g = computed.value();

  if (o.pointsMm.size() % 3 != 0)
    throw CommandError("carm: --point takes X Y Z (three numbers per point), got " +
                       std::to_string(o.pointsMm.size()) + " numbers in all");
  nlohmann::json pointsPx = nlohmann::json::array(), depths = nlohmann::json::array();
  for (size_t k = 0; k < o.pointsMm.size(); k += 3) {
    const Vec3 p(o.pointsMm[k], o.pointsMm[k + 1], o.pointsMm[k + 2]);
    if (!allFinite(p)) throw CommandError("carm: --point #" + std::to_string(k / 3 + 1) + " must be finite");
    const ProjectedPoint q = project(g, p);
    // Finite coordinates can still overflow in the projection (1e308 mm): JSON would print null.
    if (!std::isfinite(q.pixel.x) || !std::isfinite(q.pixel.y) || !std::isfinite(q.depthMm))
      throw CommandError("carm: --point #" + std::to_string(k / 3 + 1) + " (" + formatPoint(p) +
                         " mm) has no finite detector pixel: its coordinates are too large to project");
    if (!q.inFront())
      throw CommandError("carm: --point #" + std::to_string(k / 3 + 1) + " (" + formatPoint(p) +
                         ") lies at or behind the source and has no detector pixel");
    pointsPx.push_back(vec(q.pixel));
    depths.push_back(q.depthMm);
  }
  if (given(savePose)) check(saveCarmPose(o.savePoseFile, pose, calibrationPath));

  nlohmann::ordered_json out;
  out["view"] = rows(g.detectorFromWorld);
  out["projection"] = rows(g.projection);
  out["points_px"] = pointsPx;
  out["points_depth_mm"] = depths;
  out["pixel_from_projected"] = rows(g.pixelFromProjected);
  out["pixel_from_world"] = rows(g.pixelFromWorld);
  out["clip_from_world"] = rows(g.clipFromWorld);
  out["source_world"] = vec(g.sourceWorld);
  out["detector_center_world"] = vec(g.detectorCenterWorld);
  out["detector_u_world"] = vec(g.detectorUWorld);
  out["detector_v_world"] = vec(g.detectorVWorld);
  out["detector_normal_world"] = vec(g.detectorNormalWorld);
  out["isocenter_world"] = vec(g.isocenterWorld);
  out["focal_length_mm"] = g.focalLengthMm;
  out["principal_point_mm"] = vec(g.principalPointMm);
  out["detector_center_px"] = vec(g.detectorCenterPx());
  out["magnification"] = g.magnificationAtIsocenter;
  out["isocenter_mm_per_px"] = vec(g.isocenterMmPerPx());
  out["calibrated"] = g.calibrated;
  if (table) {
    out["calibration_file"] = calibrationPath;
    out["calibration_covers_pose"] = table->covers(pose.primaryDeg, pose.secondaryDeg);
  }
  out["pose"] = carmPoseToJson(pose);
  std::cout << out.dump(2) << std::endl;
}

}  // namespace

void registerCarmCommand(CLI::App& app) {
  auto state = std::make_shared<CarmCommand>();
  CarmCommand& c = *state;
  CarmOptions& o = c.o;
  c.cmd = app.add_subcommand("carm", "C-arm view/projection matrices and detector pixels of points");
  c.cmd->footer(kCarmHelp);
  c.carm = c.cmd->add_option("--carm", o.poseFile, "pose file POSE.json (format below)");
  c.primary = c.cmd->add_option("--primary", o.primaryDeg, "primary angle, deg: LAO > 0, RAO < 0")->check(inRange(kPrimaryDegRange));
  c.secondary = c.cmd->add_option("--secondary", o.secondaryDeg, "secondary angle, deg: CRA > 0, CAUD < 0")->check(inRange(kSecondaryDegRange));
  c.rotation = c.cmd->add_option("--detector-rotation", o.detectorRotationDeg,
                                 "detector rotation about the central ray, deg (default 0)")
                   ->check(inRange(kDetectorRotationDegRange));
  c.sid = c.cmd->add_option("--sid", o.sidMm, "source to image distance, mm")->check(inRange(kSidMmRange));
  c.sod = c.cmd->add_option("--sod", o.sodMm, "source to isocenter distance, mm (SOD < SID)")->check(inRange(kSodMmRange));
  c.detectorPx = c.cmd->add_option("--detector-px", o.detectorPx, "detector width and height, pixels")->expected(2)
                     ->check(inRange(kDetectorPxRange));
  c.pixelMm = c.cmd->add_option("--pixel-mm", o.pixelMm, "pixel pitch, mm: P, or PU PV")->expected(1, 2)
                  ->check(inRange(kPixelPitchMmRange));
  c.principal = c.cmd->add_option("--principal-offset-mm", o.principalOffsetMm,
                                  "where the central ray hits the detector, from its centre, mm (u v)")->expected(2)
                    ->check(inRange(kPrincipalPointOffsetMmRange));
  c.table = c.cmd->add_option("--table-offset-mm", o.tableOffsetMm, "table translation X Y Z, mm")->expected(3)
                ->check(inRange(kPositionMmRange));
  c.iso = c.cmd->add_option("--isocenter-mm", o.isocenterMm, "isocenter X Y Z (world), mm")->expected(3)
              ->check(inRange(kPositionMmRange));
  c.point = c.cmd->add_option("--point", o.pointsMm, "world point X Y Z, mm (repeatable)")->expected(3)
                ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
                ->check(inRange(kPositionMmRange));
  c.calibration = c.cmd->add_option("--calibration", o.calibrationFile,
                                    "calibration table JSON (default: ideal geometry, or the pose file's)");
  c.savePose = c.cmd->add_option("--save-pose", o.savePoseFile, "also write the resulting pose as POSE.json");
  c.cmd->callback([state]() { state->run(); });
}

}  // namespace af::app

#include "apps/angiofuse/view_options.h"

#include <algorithm>
#include <cmath>

#include "apps/angiofuse/commands.h"
#include "apps/cli/cli_values.h"
#include "geometry/carm_geometry.h"

namespace af::app {


void addCameraOptions(CLI::App* cmd, CameraArgs& a) {
  cmd->add_option("--carm", a.carm, "C-arm pose file POSE.json: the view is the C-arm's projection (detector size from the pose)");
  cmd->add_option("--calibration", a.calibration, "calibration table for --carm (default: the pose file's, else ideal)");
  cmd->add_option("--azimuth-deg", a.azimuthDeg, "orbit camera: turn about +z from the anterior view, degrees (default 0)")
      ->check(inRange(geometry::kOrbitTurnDegRange));
  cmd->add_option("--elevation-deg", a.elevationDeg, "orbit camera: tilt towards +z, degrees (default 0)")
      ->check(inRange(geometry::kOrbitElevationDegRange));
  cmd->add_option("--roll-deg", a.rollDeg, "orbit camera: roll about the view direction, degrees (default 0)")
      ->check(inRange(geometry::kOrbitTurnDegRange));
  cmd->add_option("--fov-deg", a.fovDeg, "orbit camera: vertical field of view, degrees (default 30)")
      ->check(inRange(geometry::kFovDegRange));
  cmd->add_option("--distance-mm", a.distanceMm, "orbit camera: eye distance from the centre (default: the volume fills the view)")
      ->check(inRange(geometry::kOrbitDistanceMmRange));
  cmd->add_option("--center", a.center, "orbit camera: centre X Y Z in world mm (default: the volume's centre)")
      ->expected(3)
      ->check(inRange(geometry::kPositionMmRange));
  cmd->add_flag("--ortho", a.ortho, "orbit camera: orthographic (parallel rays) instead of perspective");
  cmd->add_option("--width", a.width, "image width in pixels (default 512; --carm: the detector's)")
      ->check(inRange(geometry::kCameraPxRange));
  cmd->add_option("--height", a.height, "image height in pixels (default 512; --carm: the detector's)")
      ->check(inRange(geometry::kCameraPxRange));
}

std::unique_ptr<geometry::Camera> makeCamera(const std::string& command, const CameraArgs& a, const Volume& volume,
                                             double frameTurnDeg) {
  if (!a.carm.empty()) {
    CarmSetup setup = loadCarmSetup(command, a.carm, a.calibration);
    // --frames turns the view a degree a frame: the same direction, wrapped into the primary range.
    setup.pose.primaryDeg = std::remainder(setup.pose.primaryDeg + frameTurnDeg, 360.0);
    auto g = geometry::computeCarmGeometry(setup.pose, setup.calibration ? &*setup.calibration : nullptr);
    if (!g.ok()) throw CommandError(command + ": pose '" + a.carm + "': " + g.error().message);
    return std::make_unique<geometry::CarmCamera>(*g);
  }
  geometry::OrbitParams p;
  if (a.center.size() == 3) p.centerMm = Vec3(a.center[0], a.center[1], a.center[2]);
  render::fitOrbitToVolume(volume, p, a.center.size() == 3);
  if (!allFinite(p.centerMm)) throw CommandError(command + ": --center must be finite");
  p.azimuthDeg = std::remainder(a.azimuthDeg + frameTurnDeg, 360.0);  // within the azimuth range
  p.elevationDeg = a.elevationDeg;
  p.rollDeg = a.rollDeg;
  p.distanceMm = a.distanceMm;
  p.fovDeg = a.fovDeg;
  p.orthographic = a.ortho;
  p.width = a.width;
  p.height = a.height;
  auto cam = geometry::makeOrbitCamera(p);
  if (!cam.ok()) throw CommandError(command + ": camera: " + cam.error().message);
  return std::move(cam).value();
}

void addRenderOptions(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--mode", a.mode, "dvr | mip | minip | xray (average) | xraysum (attenuation) | cvp | iso (default dvr)")
      ->check(CLI::IsMember({"dvr", "mip", "minip", "xray", "xraysum", "cvp", "iso"}));
  cmd->add_option("--method", a.method, "raycast (every mode) | slicing (view-aligned texture slicing, dvr) (default raycast)")
      ->check(CLI::IsMember({"raycast", "slicing"}));
  cmd->add_option("--tf", a.tf, "transfer function: a preset (3dra, cta, bone, soft_tissue, mra, auto) or TF.json (default auto)");
  cmd->add_option("--classification", a.classification, "pre | post | preintegrated (default: the preset's, else post)")
      ->check(CLI::IsMember({"pre", "post", "preintegrated"}));
  cmd->add_option("--interpolation", a.interpolation, "nearest | linear | cubic (B-spline) (default linear)")
      ->check(CLI::IsMember({"nearest", "linear", "cubic"}));
  cmd->add_option("--gradient", a.gradient, "gradient operator for shading: central | sobel (default central)")
      ->check(CLI::IsMember({"central", "sobel"}));
  cmd->add_option("--step-mm", a.stepMm, "sample spacing along each ray, mm (default: the preset's, else 0.5)")
      ->check(inRange(render::kRayStepMmRange));
  cmd->add_option("--early-termination", a.earlyTermination,
                  "dvr: stop a ray when its transmittance falls below this (default 1/1024; 0: never)")
      ->check(inRange(render::kEarlyTerminationRange));
  cmd->add_flag("--shading", a.shading, "dvr: Blinn-Phong shading on gradient normals (iso is always shaded)");
  cmd->add_option("--depth-shading", a.depthShading, "darken with depth by up to this fraction, 0..1 (default 0)")
      ->check(inRange(render::kDepthShadingRange));
  cmd->add_flag("--no-skipping", a.noSkipping, "turn empty-space and result-bound skipping off (for comparison)");
  cmd->add_flag("--always-bound", a.alwaysBound,
                "mip, minip, cvp: keep the result bound on every frame, also where it skips too little to pay (for comparison)");
  cmd->add_option("--window", a.window, "scalar modes: values shown black and white (default: the volume's range)")->expected(2);
  cmd->add_option("--iso", a.iso, "iso: surface value (default: the automatic vessel wall threshold)")->expected(1);
  cmd->add_option("--iso-refine-mm", a.isoRefineMm,
                  "iso: also search between samples at this sub-step where a surface may lie, mm (default 0.05; 0: off)")
      ->check(inRange(render::kIsoRefineStepMmRange));
  cmd->add_option("--cvp-threshold", a.cvpThreshold, "cvp: vessel threshold (default: the automatic vessel wall threshold)")
      ->expected(1);
}

ResolvedRender makeRenderSettings(const std::string& command, const RenderArgs& a, const Volume& volume) {
  if (a.window.size() == 2 && (!std::isfinite(a.window[0]) || !std::isfinite(a.window[1]) || !(a.window[0] < a.window[1])))
    throw CommandError(command + ": --window needs finite LOW < HIGH");
  render::RenderSpec spec;
  spec.mode = a.mode;
  spec.method = a.method;
  spec.tf = a.tf;
  if (!a.classification.empty()) spec.classification = a.classification;
  spec.interpolation = a.interpolation;
  spec.gradient = a.gradient;
  if (a.stepMm > 0.0) spec.stepMm = a.stepMm;
  spec.earlyTermination = a.earlyTermination;
  spec.depthShading = a.depthShading;
  spec.isoRefineMm = a.isoRefineMm;
  spec.shading = a.shading;
  spec.skipping = !a.noSkipping;
  spec.adaptiveBound = !a.alwaysBound;
  if (a.window.size() == 2) spec.window = std::array<double, 2>{a.window[0], a.window[1]};
  if (!a.iso.empty()) spec.iso = a.iso[0];
  if (!a.cvpThreshold.empty()) spec.cvpThreshold = a.cvpThreshold[0];
  auto resolved = render::resolveRenderSpec(spec, volume);
  // The messages name the fields as the scene file does (tf, iso, ...), the same words as the options.
  if (!resolved.ok()) throw CommandError(command + ": " + resolved.error().message);
  return std::move(resolved).value();
}

// The rendered RGB; for xraysum without --window the grey is re-windowed over the image's own
// optical depths (its range is not known before rendering).
Image displayRgb(const Image& rgba, const render::VolumeRenderSettings& s, bool windowGiven) {
  Image rgb(rgba.width, rgba.height, 3);
  double maxDepth = 0.0;
  if (s.mode == render::CompositeMode::XraySum && !windowGiven)
    for (int y = 0; y < rgba.height; ++y)
      for (int x = 0; x < rgba.width; ++x) maxDepth = std::max(maxDepth, double(rgba.at(x, y, 3)));
  for (int y = 0; y < rgba.height; ++y)
    for (int x = 0; x < rgba.width; ++x)
      for (int c = 0; c < 3; ++c)
        rgb.at(x, y, c) = maxDepth > 0.0 ? float(1.0 - std::clamp(rgba.at(x, y, 3) / maxDepth, 0.0, 1.0)) : rgba.at(x, y, c);
  return rgb;
}

}  // namespace af::app

#include "apps/angiofuse/endoscope_options.h"

#include <cmath>

#include "angioscopy/angioscopy_preset.h"
#include "apps/angiofuse/commands.h"
#include "apps/cli/cli_values.h"
#include "geometry/carm_pose.h"

namespace af::app {

namespace {

Vec3 vectorOption(const std::string& command, const char* option, const std::vector<double>& v) {
  if (v.size() != 3) throw CommandError(command + ": " + option + " needs three numbers X Y Z");
  const Vec3 x(v[0], v[1], v[2]);
  if (!allFinite(x) || std::abs(x.x) > 1e7 || std::abs(x.y) > 1e7 || std::abs(x.z) > 1e7)
    throw CommandError(command + ": " + option + " must be finite and within 1e7 mm of the origin");
  return x;
}

}  // namespace

void addEndoscopeCameraOptions(CLI::App* cmd, EndoscopeCameraArgs& a, bool withImage) {
  cmd->add_option("--eye", a.eye, "eye position X Y Z, world mm (inside the lumen for angioscopy)")
      ->expected(3)
      ->required()
      ->check(inRange(geometry::kPositionMmRange));
  cmd->add_option("--dir", a.dir, "view direction X Y Z (need not be unit)")->expected(3)->required();
  cmd->add_option("--up", a.up, "up vector X Y Z (default 0 0 1; must not be parallel to --dir)")->expected(3);
  if (!withImage) return;
  cmd->add_option("--fov-deg", a.fovDeg, "vertical field of view, degrees (default 60)")
      ->check(inRange(geometry::kFovDegRange));
  cmd->add_option("--width", a.width, "image width in pixels (default 512)")->check(inRange(geometry::kCameraPxRange));
  cmd->add_option("--height", a.height, "image height in pixels (default 512)")->check(inRange(geometry::kCameraPxRange));
  cmd->add_option("--near-mm", a.nearMm, "near plane: rays start this far from the eye, mm (default 0.1)")
      ->check(inRange(geometry::kNearMmRange));
}

geometry::PinholeParams makeEndoscopeParams(const std::string& command, const EndoscopeCameraArgs& a) {
  geometry::PinholeParams p;
  p.eyeMm = vectorOption(command, "--eye", a.eye);
  p.direction = vectorOption(command, "--dir", a.dir);
  p.up = vectorOption(command, "--up", a.up);
  p.fovDeg = a.fovDeg;
  p.width = a.width;
  p.height = a.height;
  p.nearMm = a.nearMm;
  auto camera = geometry::PinholeCamera::create(p);
  if (!camera.ok()) throw CommandError(command + ": camera: " + camera.error().message);
  return p;
}

void addAngioscopyTfOption(CLI::App* cmd, std::string& tf) {
  cmd->add_option("--tf", tf,
                  "transfer function: a preset (angioscopy, 3dra, cta, bone, soft_tissue, mra, auto) or TF.json (default: "
                  "the volume's angioscopy preset, lumen transparent and wall opaque)");
}

render::TransferPreset loadAngioscopyTf(const std::string& command, const std::string& tf, const Volume& volume) {
  auto preset = angioscopy::angioscopyTransferPreset(volume, tf);
  if (!preset.ok()) throw CommandError(command + ": --tf: " + preset.error().message);
  return std::move(preset).value();
}

}  // namespace af::app

// angiofuse drr: one noise-free X-ray frame (DRR) of a volume through a C-arm pose.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/cli/cli_values.h"
#include "core/perspective_projection.h"
#include "fluoro/quantum_noise.h"
#include "geometry/calibration_json.h"
#include "geometry/carm_geometry.h"
#include "geometry/carm_pose_json.h"
#include "io/image_io.h"
#include "io/volume_reader.h"
#include "render/drr_geometry.h"
#include "render/drr_renderer.h"
#include "vk/context.h"
#include "vk/volume_texture.h"

namespace af::app {

CarmSetup loadCarmSetup(const std::string& command, const std::string& poseFile, const std::string& calibrationOverride) {
  CarmSetup setup;
  auto file = geometry::loadCarmPoseFile(poseFile);
  if (!file.ok()) throw CommandError(command + ": --carm: " + file.error().message);
  setup.pose = file->pose;
  setup.calibrationPath = calibrationOverride.empty() ? file->calibrationPath : calibrationOverride;
  if (!setup.calibrationPath.empty()) {
    auto table = geometry::loadCalibration(setup.calibrationPath);
    if (!table.ok()) throw CommandError(command + ": calibration: " + table.error().message);
    setup.calibration = std::move(table).value();
  }
  return setup;
}

namespace {

constexpr const char* kDrrHelp = R"(Writes the noise-free X-ray image (digitally reconstructed radiograph) of VOLUME through
the C-arm pose (POSE.json, see `angiofuse carm --help`): optical depth = sum of mu * ds along the
ray from the source to each detector pixel centre, midpoint rule at --step-mm, trilinear samples.
mu from the volume: --attenuation hu (default; CT in Hounsfield units, mu = mu_water (1 + HU/1000),
clamped at 0) or mu (voxel values are mu in 1/mm). The PNG (16 bit unless --bits 8) shows
display intensity: white = optical depth --window LOW, black = HIGH (default: the 2nd and 99.5th
percentiles of the pixels behind the patient), bright = less attenuation as on a fluoroscopy monitor.
--line-integrals OUT.nii[.gz] also writes the raw optical depths (float32, W x H x 1, pixel
pitch as spacing). Prints {"size", "gpu_ms", "total_ms", "step_mm", "depth_min", "depth_max",
"window", "device", "calibrated", ...}.)";

struct DrrArgs {
  std::string in, carm, out, lineIntegrals, calibration, attenuation = "hu", device;
  double stepMm = 0.5, muWaterPerMm = 0.0193;
  std::vector<double> window;
  int bits = 16;
};

void runDrr(const DrrArgs& a) {
  checkOutputOption("drr", "--out", a.out);
  checkOutputOption("drr", "--line-integrals", a.lineIntegrals);
  const CarmSetup setup = loadCarmSetup("drr", a.carm, a.calibration);
  auto geometryResult = geometry::computeCarmGeometry(setup.pose, setup.calibration ? &*setup.calibration : nullptr);
  if (!geometryResult.ok()) throw CommandError("drr: pose '" + a.carm + "': " + geometryResult.error().message);
  const geometry::CarmGeometry& g = geometryResult.value();
  // The geometry the kernel gets, checked with the pose named before the volume is read.
  const PerspectiveProjection projection = render::perspectiveFromCarm(g, a.stepMm);
  if (const Status p = validatePerspectiveProjection(projection); !p.ok())
    throw CommandError("drr: pose '" + a.carm + "': " + p.error().message);
  fluoro::DisplayWindow window;
  if (!a.window.empty()) {
    window = {a.window[0], a.window[1]};
    if (!fluoro::validateDisplayWindow(window).ok()) throw CommandError("drr: --window needs finite LOW < HIGH");
  }

  auto volume = io::readVolume(a.in);
  if (!volume.ok()) throw CommandError("drr: --in: " + volume.error().message);
  const AttenuationMap attenuation = a.attenuation == "mu" ? AttenuationMap{1.0, 0.0} : AttenuationMap::fromHounsfield(a.muWaterPerMm);

  vk::ContextOptions contextOptions;
  contextOptions.device = a.device;
  auto ctx = vk::Context::create(contextOptions);
  if (!ctx.ok()) throw CommandError("drr: " + ctx.error().message);
  auto texture = vk::uploadVolume(**ctx, *volume);
  if (!texture.ok()) throw CommandError("drr: uploading '" + a.in + "': " + texture.error().message);
  const render::DrrRenderer drr = unwrap(render::DrrRenderer::create(**ctx));
  render::KernelTiming timing;
  const Image depth = unwrap(drr.lineIntegrals(*texture, volume->voxelFromWorld(), projection, attenuation, &timing));

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool finite = true;
  for (float v : depth.pixels) lo = std::min(lo, double(v)), hi = std::max(hi, double(v)), finite = finite && std::isfinite(v);
  if (!finite)  // never write an image of NaN or print what JSON shows as null
    throw CommandError("drr: the line integrals of '" + a.in + "' through pose '" + a.carm + "' are not finite");
  if (a.window.empty()) window = fluoro::displayWindowForDepth(depth);
  check(io::writePng(fluoro::displayFromDepth(depth, window), a.out, {0.0, 1.0}, a.bits));
  if (!a.lineIntegrals.empty()) {
    Volume out = unwrap(Volume::create({depth.width, depth.height, 1}, VoxelType::Float32,
                                       Volume::axisAlignedWorldFromVoxel({g.pixelPitchMm.x, g.pixelPitchMm.y, 1.0}, Vec3(0.0))));
    std::copy(depth.pixels.begin(), depth.pixels.end(), out.data<float>());
    const Status written = io::writeVolume(out, a.lineIntegrals);
    if (!written.ok()) throw CommandError("drr: --line-integrals: " + written.error().message);
  }

  nlohmann::ordered_json result;
  result["out"] = a.out;
  result["size"] = {depth.width, depth.height};
  result["gpu_ms"] = timing.gpuMs;
  result["total_ms"] = timing.totalMs;
  result["step_mm"] = a.stepMm;
  result["depth_min"] = lo;
  result["depth_max"] = hi;
  result["window"] = {window.depthLow, window.depthHigh};
  result["bits"] = a.bits;
  result["attenuation"] = a.attenuation;
  result["calibrated"] = g.calibrated;
  if (!setup.calibrationPath.empty()) result["calibration_file"] = setup.calibrationPath;
  result["magnification"] = g.magnificationAtIsocenter;
  result["isocenter_mm_per_px"] = {g.isocenterMmPerPx().x, g.isocenterMmPerPx().y};
  if (!a.lineIntegrals.empty()) result["line_integrals"] = a.lineIntegrals;
  result["device"] = (*ctx)->deviceName();
  result["pose"] = geometry::carmPoseToJson(setup.pose);
  printResult(nlohmann::json(result));
}

}  // namespace

void registerDrrCommand(CLI::App& app) {
  auto a = std::make_shared<DrrArgs>();
  CLI::App* cmd = app.add_subcommand("drr", "noise-free X-ray image (DRR) of a volume through a C-arm pose");
  cmd->footer(kDrrHelp);
  cmd->add_option("--in", a->in, "volume (NIfTI, DICOM folder, raw + JSON)")->required();
  cmd->add_option("--carm", a->carm, "C-arm pose file POSE.json")->required();
  cmd->add_option("--out", a->out, "output PNG")->required();
  cmd->add_option("--step-mm", a->stepMm, "sample spacing along each ray, mm (default 0.5)")->check(inRange(kDrrStepMmRange));
  cmd->add_option("--line-integrals", a->lineIntegrals, "also write the optical depths as float NIfTI (.nii/.nii.gz)");
  cmd->add_option("--calibration", a->calibration, "calibration table (default: the pose file's, else ideal)");
  cmd->add_option("--attenuation", a->attenuation, "hu (CT, default) or mu (values are mu in 1/mm)")
      ->check(CLI::IsMember({"hu", "mu"}));
  cmd->add_option("--mu-water", a->muWaterPerMm, "water attenuation for --attenuation hu, 1/mm (default 0.0193)")
      ->check(inRange(kMuWaterPerMmRange));
  cmd->add_option("--window", a->window, "optical depths shown white and black (default: 2nd and 99.5th percentiles in the patient)")
      ->expected(2);
  cmd->add_option("--bits", a->bits, "PNG bit depth, 8 or 16 (default 16)")->check(CLI::IsMember({8, 16}));
  cmd->add_option("--device", a->device, "Vulkan device name substring or index (default: $ANGIOFUSE_DEVICE, GPU, lavapipe)");
  cmd->callback([a]() { runDrr(*a); });
}

}  // namespace af::app

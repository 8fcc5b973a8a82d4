// angiofuse fluoro: a simulated fluoroscopy run (CT head phantom + guidewire advancing along a
// 3DRA vessel, quantum noise) written as a PNG sequence or an MJPG video.
#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/cli/cli_values.h"
#include "fluoro/fluoro_simulator.h"
#include "geometry/carm_pose_json.h"
#include "io/frame_files.h"
#include "io/transform_json.h"
#include "sim/phantom.h"
#include "vk/context.h"

namespace af::app {

namespace {

constexpr const char* kFluoroHelp = R"(Simulates a fluoroscopy run through the C-arm pose (POSE.json, see `angiofuse carm --help`):
per frame the GPU DRR of the CT head phantom (--size small: 128 grid, seed: 256 x 256 x 198),
plus a 0.36 mm guidewire (steel shaft, 30 mm platinum tip) whose tip advances at --wire-speed
mm/s along the phantom's vessel route (--target avm: trunk to the AVM feeder, aneurysm: trunk to
the sac), Poisson quantum noise at --dose unattenuated quanta per pixel, and the log display
transform (bright = less attenuation). --sweep-primary-deg A turns the C-arm by A degrees over
the run. Frames are deterministic per --seed. --out DIR writes DIR/frame_00000.png ... (16 bit),
--out FILE.avi an 8-bit MJPG video. --patient-motion T.json moves the patient (phantom and wire)
rigidly by the file's matrix: a point at X is now at M X (to test `angiofuse motion-check`).
Prints {"frames", "fps", "per_frame_ms": {...}, ...}.)";

struct FluoroArgs {
  std::string carm, out, calibration, size = "small", target = "avm", device, patientMotion;
  int frames = 30, seed = 1;
  double fps = 15.0, dose = 5000.0, sweepPrimaryDeg = 0.0, stepMm = 1.0, wireSpeedMmPerS = 15.0;
  double wireStartFraction = 0.5;
  bool noNoise = false;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

void runFluoro(const FluoroArgs& a) {
  if (a.fps != 15.0 && a.fps != 30.0 && a.fps != 7.5)
    throw CommandError("fluoro: --fps must be 7.5, 15 or 30 (pulsed fluoroscopy rates), got " + std::to_string(a.fps));
  const CarmSetup setup = loadCarmSetup("fluoro", a.carm, a.calibration);
  const auto target = fluoro::vesselTargetFromName(a.target);
  if (!target.ok()) throw CommandError("fluoro: --target: " + target.error().message);

  const auto t0 = std::chrono::steady_clock::now();
  sim::PhantomOptions phantomOptions;
  phantomOptions.kind = sim::PhantomKind::Ct;
  phantomOptions.size = a.size == "seed" ? 256 : 128;
  Mat4 patientMotion(1.0);
  if (!a.patientMotion.empty()) {
    auto m = io::readTransformFile(a.patientMotion);
    if (!m.ok()) throw CommandError("fluoro: --patient-motion: " + m.error().message);
    patientMotion = *m;
  }
  const sim::Phantom ct = unwrap(sim::generatePhantom(phantomOptions));
  const double phantomMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // The vessels live in the fixed (3DRA) world; the CT's world is that world moved by movingFromFixed.
  const fluoro::MovedPatient patient = fluoro::movePatient(
      ct.volume, fluoro::transformPath(unwrap(fluoro::guidewirePathTo(ct.anatomy.vessels, *target)), ct.movingFromFixed),
      patientMotion);
  const fluoro::GuidewirePath& path = patient.path;

  fluoro::FluoroSimulatorOptions o;
  o.frameCount = a.frames;
  o.framesPerSecond = a.fps;
  o.stepMm = a.stepMm;
  o.photonsPerPixel = a.dose;
  o.quantumNoise = !a.noNoise;
  o.seed = uint64_t(a.seed);
  o.wireStartMm = a.wireStartFraction * path.lengthMm();
  o.wireSpeedMmPerS = a.wireSpeedMmPerS;
  const Status valid = fluoro::validateFluoroSimulatorOptions(o);
  if (!valid.ok()) throw CommandError("fluoro: " + valid.error().message);

  vk::ContextOptions contextOptions;
  contextOptions.device = a.device;
  auto ctx = vk::Context::create(contextOptions);
  if (!ctx.ok()) throw CommandError("fluoro: " + ctx.error().message);
  const fluoro::PoseAtFrame poses = a.sweepPrimaryDeg != 0.0 ? fluoro::primarySweep(setup.pose, a.sweepPrimaryDeg, a.frames)
                                                             : fluoro::fixedPose(setup.pose);
  auto sim = fluoro::FluoroSimulator::create(**ctx, patient.volume, path, poses, setup.calibration, o);
  if (!sim.ok()) throw CommandError("fluoro: " + sim.error().message);
  auto writer = io::createFrameWriter(a.out, (*sim)->width(), (*sim)->height(), a.fps);
  if (!writer.ok()) throw CommandError("fluoro: --out: " + writer.error().message);

  std::vector<double> frameMs, drrGpuMs, writeMs;
  nlohmann::json tips = nlohmann::json::array();
  for (int i = 0; i < a.frames; ++i) {
    const fluoro::SimulatedFrame f = unwrap((*sim)->simulate(i));
    const auto w0 = std::chrono::steady_clock::now();
    check((*writer)->write(f.frame.image));
    writeMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
    frameMs.push_back(f.frameMs);
    drrGpuMs.push_back(f.drrGpuMs);
    if (i == 0 || i == a.frames - 1) tips.push_back({{"frame", i}, {"inserted_mm", f.insertedMm}, {"tip_px", {f.tipPx.x, f.tipPx.y}}});
  }
  check((*writer)->close());

  nlohmann::ordered_json result;
  result["out"] = a.out;
  result["frames"] = a.frames;
  result["fps"] = a.fps;
  result["width"] = (*sim)->width();
  result["height"] = (*sim)->height();
  result["per_frame_ms"] = {{"p50", percentile(frameMs, 0.5)}, {"p95", percentile(frameMs, 0.95)},
                            {"drr_gpu_p50", percentile(drrGpuMs, 0.5)}, {"write_p50", percentile(writeMs, 0.5)}};
  result["phantom_ms"] = phantomMs;
  result["size"] = a.size;
  result["dose_quanta_per_px"] = a.dose;
  result["noise"] = !a.noNoise;
  result["seed"] = a.seed;
  result["step_mm"] = a.stepMm;
  result["target"] = a.target;
  result["route_length_mm"] = path.lengthMm();
  result["wire_speed_mm_s"] = a.wireSpeedMmPerS;
  result["tip"] = tips;
  result["sweep_primary_deg"] = a.sweepPrimaryDeg;
  result["window"] = {(*sim)->displayWindow().depthLow, (*sim)->displayWindow().depthHigh};
  if (!setup.calibrationPath.empty()) result["calibration_file"] = setup.calibrationPath;
  result["device"] = (*ctx)->deviceName();
  result["pose"] = geometry::carmPoseToJson(setup.pose);
  if (!a.patientMotion.empty()) result["patient_motion"] = a.patientMotion;
  printResult(nlohmann::json(result));
}

}  // namespace

void registerFluoroCommand(CLI::App& app) {
  auto a = std::make_shared<FluoroArgs>();
  CLI::App* cmd = app.add_subcommand("fluoro", "simulated fluoroscopy run (CT phantom + guidewire) to PNGs or a video");
  cmd->footer(kFluoroHelp);
  cmd->add_option("--carm", a->carm, "C-arm pose file POSE.json")->required();
  cmd->add_option("--out", a->out, "output folder (PNG sequence) or FILE.avi (MJPG)")->required();
  cmd->add_option("--frames", a->frames, "number of frames (default 30)")->check(inRange(fluoro::kFluoroFrameCountRange));
  cmd->add_option("--fps", a->fps, "frames per second: 7.5, 15 (default) or 30");
  cmd->add_option("--size", a->size, "CT phantom: small (128 grid) or seed (256 x 256 x 198)")
      ->check(CLI::IsMember({"small", "seed"}));
  cmd->add_option("--dose", a->dose, "unattenuated quanta per detector pixel, N0 (default 5000)")
      ->check(inRange(fluoro::kDoseQuantaRange));
  cmd->add_option("--seed", a->seed, "noise seed (default 1)");
  cmd->add_flag("--no-noise", a->noNoise, "expected counts instead of Poisson draws");
  cmd->add_option("--sweep-primary-deg", a->sweepPrimaryDeg, "turn the primary angle by this much over the run")
      ->check(inRange(fluoro::kSweepPrimaryDegRange));
  cmd->add_option("--step-mm", a->stepMm, "DRR sample spacing, mm (default 1)")->check(inRange(kDrrStepMmRange));
  cmd->add_option("--target", a->target, "vessel route: avm (default) or aneurysm")->check(CLI::IsMember({"avm", "aneurysm"}));
  cmd->add_option("--wire-speed", a->wireSpeedMmPerS, "tip advance, mm/s (default 15)")->check(inRange(fluoro::kWireSpeedMmPerSRange));
  cmd->add_option("--wire-start", a->wireStartFraction, "inserted fraction of the route at frame 0 (default 0.5)")
      ->check(inRange(fluoro::kWireStartFractionRange));
  cmd->add_option("--calibration", a->calibration, "calibration table (default: the pose file's, else ideal)");
  cmd->add_option("--patient-motion", a->patientMotion, "T.json: the patient moved rigidly, X -> M X");
  cmd->add_option("--device", a->device, "Vulkan device name substring or index");
  cmd->callback([a]() { runFluoro(*a); });
}

}  // namespace af::app

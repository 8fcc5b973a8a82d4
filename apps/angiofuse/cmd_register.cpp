// angiofuse register --fixed F --moving M --out T.json [--init T.json] [--metric mi|nmi]
//                    [--bins N] [--levels N] [--samples N] [--prealign auto|com|none]
//                    [--symmetric] [--polish] [--backend auto|gpu|cpu] [--device NAME]
//                    [--fixed-mask M.nii.gz] [--moving-mask M.nii.gz] [--no-auto-mask]
//                    [--no-global-search] [--search-deg D] [--search-mm T] [--out-itk T.tfm]
// Rigid MI registration (engine/registration): writes movingFromFixed to T.json (and, with
// --out-itk, as an ITK transform file in LPS), prints one JSON object, and one progress line
// per pyramid level on stderr. --init takes a T.json or an ITK .tfm. Every result carries a
// verdict (registration/verdict.h): "confirmed", or the reason it is not. A result that is not
// confirmed is still written, with that verdict in T.json (so the fused view can show it as
// unconfirmed), but the command says why on stderr and exits with code 3, so a script that
// checks only the exit status cannot take it for a success. Bad input (a mask on another grid
// or empty, a transform that is not rigid) fails before anything is written.
#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/cli/cli_values.h"
#include "io/itk_transform.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "registration/registration.h"
#include "registration/rigid_parameters.h"
#include "vk/context.h"

namespace af::app {

namespace {
struct RegisterArgs {
  std::string fixed, moving, out, init, metric = "mi", prealign = "auto", backend = "auto", device;
  std::string fixedMask, movingMask, outItk;
  int bins = 64, levels = 0;
  int64_t samples = 1 << 18;
  bool symmetric = false, polish = false, noAutoMask = false, noGlobalSearch = false;
  double searchDeg = 20.0, searchMm = 15.0;
};

constexpr int kNotConvergedExit = 3;

Volume readOrThrow(const std::string& path, const char* option) {
  auto v = io::readVolume(path);
  if (!v.ok()) throw CommandError(std::string("register: ") + option + ": " + v.error().message);
  return std::move(v).value();
}

void run(const RegisterArgs& a) {
  checkOutputOption("register", "--out", a.out);  // before minutes of optimisation, not after
  if (!a.outItk.empty()) checkOutputOption("register", "--out-itk", a.outItk);
  registration::RegistrationOptions o;
  o.metric = unwrap(registration::metricKindFromName(a.metric));
  o.preAlignment = unwrap(registration::preAlignmentFromName(a.prealign));
  o.bins = a.bins;
  o.levels = a.levels;
  o.maxSamplesPerLevel = a.samples;
  o.symmetric = a.symmetric;
  o.polish = a.polish;
  o.automaticMasks = !a.noAutoMask;
  o.globalSearch = !a.noGlobalSearch;
  o.searchRotationDeg = a.searchDeg;
  o.searchTranslationMm = a.searchMm;
  if (!a.init.empty()) {
    auto init = io::readRigidTransformAnyFormat(a.init);
    if (!init.ok()) throw CommandError("register: --init: " + init.error().message);
    o.initialMovingFromFixed = *init;
  }
  check(registration::validateRegistrationOptions(o));
  const Volume fixed = readOrThrow(a.fixed, "--fixed");
  const Volume moving = readOrThrow(a.moving, "--moving");
  const Status inputs = registration::validateRegistrationInputs(fixed, moving, "--fixed '" + a.fixed + "'",
                                                                 "--moving '" + a.moving + "'");
  if (!inputs.ok()) throw CommandError("register: " + inputs.error().message);
  // Masks are checked against their volume's grid here, so a bad one fails before the work.
  Volume fixedMask, movingMask;
  if (!a.fixedMask.empty()) {
    const Volume file = readOrThrow(a.fixedMask, "--fixed-mask");
    auto m = registration::maskForImage(file, fixed, "--fixed-mask '" + a.fixedMask + "'", "--fixed '" + a.fixed + "'");
    if (!m.ok()) throw CommandError("register: " + m.error().message);
    fixedMask = std::move(m).value();
    o.fixedMask = &fixedMask;
  }
  if (!a.movingMask.empty()) {
    const Volume file = readOrThrow(a.movingMask, "--moving-mask");
    auto m = registration::maskForImage(file, moving, "--moving-mask '" + a.movingMask + "'",
                                        "--moving '" + a.moving + "'");
    if (!m.ok()) throw CommandError("register: " + m.error().message);
    movingMask = std::move(m).value();
    o.movingMask = &movingMask;
  }

  std::unique_ptr<vk::Context> ctx;
  if (a.backend != "cpu") {
    vk::ContextOptions co;
    co.device = a.device;
    auto created = vk::Context::create(co);
    if (created.ok()) ctx = std::move(created).value();
    else if (a.backend == "gpu") throw CommandError("register: " + created.error().message);
    else std::fprintf(stderr, "register: no Vulkan device (%s); using the CPU path\n", created.error().message.c_str());
  }
  if (a.backend == "gpu") o.metricBackend = registration::RegistrationOptions::MetricBackend::Device;
  auto progress = [](const registration::RegistrationProgress& p) {
    if (p.levelFinished)
      std::fprintf(stderr, "register: level %d of %d done: %s %.6f after %d evaluations\n", p.levelCount - p.level,
                   p.levelCount, "metric", p.value, p.evaluations);
    return true;
  };
  auto result = registration::registerRigid(fixed, moving, o, ctx.get(), progress);
  if (!result.ok()) throw CommandError("register: " + result.error().message);
  const registration::RegistrationResult& r = *result;

  nlohmann::json extra{{"metric", a.metric}, {"value", r.value}, {"converged", r.converged},
                       {"confidence", r.verdict.confidence}, {"verdict", r.verdict.reason}};
  check(io::writeTransformFile(r.movingFromFixed, a.out, extra));
  if (!a.outItk.empty()) check(io::writeItkTransformFile(r.movingFromFixed, a.outItk));
  nlohmann::json levels = nlohmann::json::array();
  for (const registration::LevelReport& l : r.levels)
    levels.push_back({{"level", l.level}, {"fixed_dims", {l.fixedDims.x, l.fixedDims.y, l.fixedDims.z}},
                      {"moving_dims", {l.movingDims.x, l.movingDims.y, l.movingDims.z}},
                      {"fixed_spacing_mm", l.fixedSpacingMm}, {"samples", l.samples}, {"stride", l.strideVoxels},
                      {"evaluations", l.evaluations}, {"iterations", l.iterations}, {"value", l.value},
                      {"converged", l.converged}, {"stop_reason", l.stopReason}, {"polish", l.polish}, {"backend", l.backend},
                      {"seconds", l.seconds}});
  nlohmann::json out;
  out["moving_from_fixed"] = matrixJson(r.movingFromFixed);
  out["metric"] = a.metric;
  out["value"] = r.value;
  out["evaluations"] = r.evaluations;
  out["seconds"] = r.seconds;
  out["converged"] = r.converged;
  out["overlap_fraction"] = r.overlapFraction;
  out["shared_information"] = r.sharedInformation;
  out["backend"] = r.backend;
  out["device"] = ctx ? ctx->deviceName() : "cpu";
  out["pre_alignment"] = r.preAlignmentUsed;
  out["start_moving_from_fixed"] = matrixJson(r.startMovingFromFixed);
  out["rotation_deg"] = registration::rotationAngleDeg(r.movingFromFixed);
  out["bins"] = a.bins;
  out["symmetric"] = a.symmetric;
  out["polish"] = a.polish;
  out["levels"] = levels;
  out["out"] = a.out;
  if (!a.outItk.empty()) out["out_itk"] = a.outItk;
  out["fixed_mask"] = {{"kind", r.fixedMask}, {"fraction", r.fixedMaskFraction}};
  out["moving_mask"] = {{"kind", r.movingMask}, {"fraction", r.movingMaskFraction}};
  out["symmetric_used"] = r.symmetricUsed;
  out["all_samples_used"] = r.allSamplesUsed;
  out["search_poses"] = r.searchPoses;
  const registration::VerdictEvidence& e = r.evidence;
  out["evidence"] = {{"converged", e.converged},           {"peak_drop", e.peakDrop},
                     {"peak_step_mm", e.peakStepMm},       {"runner_up_gap", e.runnerUpGap},
                     {"runner_up_distance_mm", e.runnerUpDistanceMm}, {"local_searches", e.localSearches},
                     {"overlap_fraction", e.overlapFraction}, {"shared_information", e.sharedInformation},
                     {"beyond_search_range", e.beyondSearch}};
  out["confidence"] = r.verdict.confidence;
  out["verdict"] = r.verdict.reason;
  out["verdict_detail"] = r.verdict.detail;
  printResult(out);
  if (!r.verdict.confirmed) {
    std::string why = r.verdict.detail;
    if (!r.converged) why += " (" + r.levels.back().stopReason + " at the finest level)";
    throw CommandError("register: the result is not trustworthy: " + why + "; the estimate in '" + a.out +
                           "' is marked \"verdict\": \"" + r.verdict.reason + "\" and is not a verified registration",
                       kNotConvergedExit);
  }
}
}  // namespace

void registerRegisterCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("register", "Rigid registration by mutual information: writes movingFromFixed");
  auto a = std::make_shared<RegisterArgs>();
  cmd->add_option("--fixed", a->fixed, "fixed volume (e.g. the 3DRA)")->required();
  cmd->add_option("--moving", a->moving, "moving volume (e.g. the CT or MR)")->required();
  cmd->add_option("--out", a->out, "output transform file T.json (movingFromFixed)")->required();
  cmd->add_option("--init", a->init, "initial movingFromFixed (T.json or ITK .tfm in LPS), e.g. a rough manual alignment");
  cmd->add_option("--out-itk", a->outItk, "also write the result as an ITK transform file (.tfm, LPS; 3D Slicer and ITK read it)");
  cmd->add_option("--fixed-mask", a->fixedMask, "sample the fixed volume only where this mask (same grid) is non-zero");
  cmd->add_option("--moving-mask", a->movingMask,
                  "sample the moving volume only where this mask (same grid) is non-zero (turns on --symmetric: only its inverse half samples the moving grid)");
  cmd->add_flag("--no-auto-mask", a->noAutoMask,
                "do not mask volumes that are mostly one value (vessel-only, background masked) automatically");
  cmd->add_flag("--no-global-search", a->noGlobalSearch, "start the local optimiser at the start only");
  cmd->add_option("--search-deg", a->searchDeg, "rotation range of the global search (degrees, default 20)")
      ->check(inRange(registration::kSearchRotationDegRange));
  cmd->add_option("--search-mm", a->searchMm, "translation range of the global search (mm, default 15)")
      ->check(inRange(registration::kSearchTranslationMmRange));
  cmd->add_option("--metric", a->metric, "mi (Maes) or nmi (Studholme)")->check(CLI::IsMember({"mi", "nmi"}));
  cmd->add_option("--bins", a->bins, "joint histogram bins per axis (4..256 on the CPU, 4..64 on a GPU with 32 KiB of shared memory; default 64)")
      ->check(inRange(registration::kHistogramBinsRange));
  cmd->add_option("--levels", a->levels, "pyramid levels (0: automatic, coarsest grid >= 24 voxels)")
      ->check(inRange(registration::kPyramidLevelsRange));
  cmd->add_option("--samples", a->samples, "fixed samples per evaluation at each level (default 262144)")
      ->check(inRange(registration::kSamplesPerLevelRange));
  cmd->add_flag("--symmetric", a->symmetric,
                "inverse-consistent metric: mean of MI on the fixed grid under T and on the moving grid under "
                "T^-1 (twice the cost per evaluation; removes the one-directional estimate's bias)");
  cmd->add_flag("--polish", a->polish,
                "finish with Newton steps on a quadratic model of the metric fitted over a 1/40-voxel stencil "
                "(73 evaluations per step, two or three steps)");
  cmd->add_option("--prealign", a->prealign, "auto (better of start and centre-of-mass alignment), com, none")
      ->check(CLI::IsMember({"auto", "com", "none"}));
  cmd->add_option("--backend", a->backend, "auto (the device on a GPU; the CPU path without one or on a CPU device such as lavapipe, where it is faster), gpu (the device, whatever its type) or cpu")->check(CLI::IsMember({"auto", "gpu", "cpu"}));
  cmd->add_option("--device", a->device, "Vulkan device name substring or index");
  cmd->callback([a] { run(*a); });
}

}  // namespace af::app

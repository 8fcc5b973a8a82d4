// angiofuse register --fixed F --moving M --out T.json [--init T.json] [--metric mi|nmi]
//                    [--bins N] [--levels N] [--samples N] [--prealign auto|com|none]
//                    [--symmetric] [--polish] [--backend auto|gpu|cpu] [--device NAME]
// Rigid MI registration (engine/registration): writes movingFromFixed to T.json, prints one
// JSON object, and one progress line per pyramid level on stderr. A run whose optimizer did
// not meet its tolerances still writes its estimate and prints "converged": false, but says so
// on stderr and exits with code 3, so a script that checks only the exit status cannot take
// it for a success.
#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "registration/registration.h"
#include "registration/rigid_parameters.h"
#include "vk/context.h"

namespace af::app {

namespace {
struct RegisterArgs {
  std::string fixed, moving, out, init, metric = "mi", prealign = "auto", backend = "auto", device;
  int bins = 64, levels = 0;
  int64_t samples = 1 << 18;
  bool symmetric = false, polish = false;
};

constexpr int kNotConvergedExit = 3;

Volume readOrThrow(const std::string& path, const char* option) {
  auto v = io::readVolume(path);
  if (!v.ok()) throw CommandError(std::string("register: ") + option + ": " + v.error().message);
  return std::move(v).value();
}

void run(const RegisterArgs& a) {
  checkOutputOption("register", "--out", a.out);  // before minutes of optimisation, not after
  registration::RegistrationOptions o;
  o.metric = unwrap(registration::metricKindFromName(a.metric));
  o.preAlignment = unwrap(registration::preAlignmentFromName(a.prealign));
  o.bins = a.bins;
  o.levels = a.levels;
  o.maxSamplesPerLevel = a.samples;
  o.symmetric = a.symmetric;
  o.polish = a.polish;
  if (!a.init.empty()) {
    auto init = io::readTransformFile(a.init);
    if (!init.ok()) throw CommandError("register: --init: " + init.error().message);
    o.initialMovingFromFixed = *init;
  }
  check(registration::validateRegistrationOptions(o));
  const Volume fixed = readOrThrow(a.fixed, "--fixed");
  const Volume moving = readOrThrow(a.moving, "--moving");
  const Status inputs = registration::validateRegistrationInputs(fixed, moving, "--fixed '" + a.fixed + "'",
                                                                 "--moving '" + a.moving + "'");
  if (!inputs.ok()) throw CommandError("register: " + inputs.error().message);

  std::unique_ptr<vk::Context> ctx;
  if (a.backend != "cpu") {
    vk::ContextOptions co;
    co.device = a.device;
    auto created = vk::Context::create(co);
    if (created.ok()) ctx = std::move(created).value();
    else if (a.backend == "gpu") throw CommandError("register: " + created.error().message);
    else std::fprintf(stderr, "register: no Vulkan device (%s); using the CPU path\n", created.error().message.c_str());
  }
  auto progress = [](const registration::RegistrationProgress& p) {
    if (p.levelFinished)
      std::fprintf(stderr, "register: level %d of %d done: %s %.6f after %d evaluations\n", p.levelCount - p.level,
                   p.levelCount, "metric", p.value, p.evaluations);
    return true;
  };
  auto result = registration::registerRigid(fixed, moving, o, ctx.get(), progress);
  if (!result.ok()) throw CommandError("register: " + result.error().message);
  const registration::RegistrationResult& r = *result;

  nlohmann::json extra{{"metric", a.metric}, {"value", r.value}, {"converged", r.converged}};
  check(io::writeTransformFile(r.movingFromFixed, a.out, extra));
  nlohmann::json levels = nlohmann::json::array();
  for (const registration::LevelReport& l : r.levels)
    levels.push_back({{"level", l.level}, {"fixed_dims", {l.fixedDims.x, l.fixedDims.y, l.fixedDims.z}},
                      {"moving_dims", {l.movingDims.x, l.movingDims.y, l.movingDims.z}},
                      {"fixed_spacing_mm", l.fixedSpacingMm}, {"samples", l.samples}, {"stride", l.strideVoxels},
                      {"evaluations", l.evaluations}, {"iterations", l.iterations}, {"value", l.value},
                      {"converged", l.converged}, {"stop_reason", l.stopReason}, {"polish", l.polish},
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
  printResult(out);
  if (!r.converged)
    throw CommandError("register: the optimizer did not converge (" + r.levels.back().stopReason +
                           " at the finest level); the estimate in '" + a.out + "' is not a verified registration",
                       kNotConvergedExit);
}
}  // namespace

void registerRegisterCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("register", "Rigid registration by mutual information: writes movingFromFixed");
  auto a = std::make_shared<RegisterArgs>();
  cmd->add_option("--fixed", a->fixed, "fixed volume (e.g. the 3DRA)")->required();
  cmd->add_option("--moving", a->moving, "moving volume (e.g. the CT or MR)")->required();
  cmd->add_option("--out", a->out, "output transform file T.json (movingFromFixed)")->required();
  cmd->add_option("--init", a->init, "initial movingFromFixed (T.json), e.g. a rough manual alignment");
  cmd->add_option("--metric", a->metric, "mi (Maes) or nmi (Studholme)")->check(CLI::IsMember({"mi", "nmi"}));
  cmd->add_option("--bins", a->bins, "joint histogram bins per axis (4..256 on the CPU, 4..64 on a GPU with 32 KiB of shared memory; default 64)");
  cmd->add_option("--levels", a->levels, "pyramid levels (0: automatic, coarsest grid >= 24 voxels)");
  cmd->add_option("--samples", a->samples, "fixed samples per evaluation at each level (default 262144)");
  cmd->add_flag("--symmetric", a->symmetric,
                "inverse-consistent metric: mean of MI on the fixed grid under T and on the moving grid under "
                "T^-1 (twice the cost per evaluation; removes the one-directional estimate's bias)");
  cmd->add_flag("--polish", a->polish,
                "finish with Newton steps on a quadratic model of the metric fitted over a 1/40-voxel stencil "
                "(73 evaluations per step, two or three steps)");
  cmd->add_option("--prealign", a->prealign, "auto (better of start and centre-of-mass alignment), com, none")
      ->check(CLI::IsMember({"auto", "com", "none"}));
  cmd->add_option("--backend", a->backend, "auto (GPU, else CPU), gpu or cpu")->check(CLI::IsMember({"auto", "gpu", "cpu"}));
  cmd->add_option("--device", a->device, "Vulkan device name substring or index");
  cmd->callback([a] { run(*a); });
}

}  // namespace af::app

// angiofuse phantom: writes a seeded 3DRA-like, CT-like or MR-like head phantom as NIfTI.
#include <memory>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/cli/cli_values.h"
#include "geometry/carm_pose.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "sim/phantom.h"

namespace af::app {

namespace {
struct PhantomArgs {
  std::string kind, out, movingFromFixed, maskOut;
  int size = 0;
  uint64_t seed = 1, anatomySeed = 1;
  std::vector<double> originOffset;
  bool noNoise = false;
};
}  // namespace

void registerPhantomCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("phantom", "Generate a deterministic head phantom (3DRA, CT or MR) as NIfTI");
  auto a = std::make_shared<PhantomArgs>();
  cmd->add_option("--kind", a->kind, "angio (3DRA-like), ct or mr")->required()->check(CLI::IsMember({"angio", "ct", "mr"}));
  cmd->add_option("--out", a->out, "output volume (.nii, .nii.gz)")->required();
  cmd->add_option("--size", a->size, "largest grid dimension (16..1024; default: the seed's 256)")
      ->check(inRange(sim::kPhantomSizeRange));
  cmd->add_option("--seed", a->seed, "noise seed");
  cmd->add_option("--anatomy-seed", a->anatomySeed, "vessel-tree layout seed (same for a 3DRA and its CT/MR)");
  cmd->add_option("--moving-from-fixed", a->movingFromFixed,
                  "T.json: place the anatomy under this rigid movingFromFixed (registration ground truth)");
  cmd->add_option("--origin-offset", a->originOffset, "grid centre in the phantom's own world, mm")
      ->expected(3)
      ->check(inRange(geometry::kPositionMmRange));
  cmd->add_option("--mask", a->maskOut, "angio only: also write the ground-truth vessel mask here");
  cmd->add_flag("--no-noise", a->noNoise, "noise-free volume");
  cmd->callback([a] {
    checkOutputOption("phantom", "--out", a->out);
    checkOutputOption("phantom", "--mask", a->maskOut);
    sim::PhantomOptions options;
    options.kind = unwrap(sim::phantomKindFromName(a->kind));
    options.size = a->size;
    options.seed = a->seed;
    options.anatomySeed = a->anatomySeed;
    options.withNoise = !a->noNoise;
    if (!a->movingFromFixed.empty()) options.movingFromFixed = unwrap(io::readTransformFile(a->movingFromFixed));
    if (!a->originOffset.empty()) options.originOffsetMm = {a->originOffset[0], a->originOffset[1], a->originOffset[2]};
    if (!a->maskOut.empty() && options.kind != sim::PhantomKind::Angio)
      throw CommandError("--mask is only available for --kind angio");
    const sim::Phantom phantom = unwrap(sim::generatePhantom(options));
    check(io::writeVolume(phantom.volume, a->out));
    if (!a->maskOut.empty()) check(io::writeVolume(phantom.vesselMask, a->maskOut));
    nlohmann::json result = io::volumeInfoJson(phantom.volume);
    result["kind"] = a->kind;
    result["out"] = a->out;
    result["moving_from_fixed"] = matrixJson(phantom.movingFromFixed);
    result["generation_seconds"] = phantom.generationSeconds;
    result["threads"] = phantom.threadsUsed;
    if (!a->maskOut.empty()) result["mask"] = a->maskOut;
    printResult(result);
  });
}

}  // namespace af::app

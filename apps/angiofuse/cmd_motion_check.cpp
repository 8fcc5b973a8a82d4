// angiofuse motion-check: has the patient moved since the 3-D data were registered to the
// C-arm? Compares a fluoroscopy frame (and optionally a second view) with the DRR of the
// registered volume through the frame's C-arm pose (motion/motion_check.h) and, with
// --estimate, computes the rigid correction by 2-D/3-D registration.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "apps/cli/cli_values.h"
#include "geometry/carm_pose_json.h"
#include "io/image_io.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "motion/motion_check.h"
#include "vk/context.h"

namespace af::app {

namespace {

constexpr int kNotTrustworthyExit = 3;

constexpr const char* kMotionCheckHelp = R"(Compares each fluoroscopy frame (8- or 16-bit grey PNG or TIFF, bright = less attenuation, the
size of its pose's detector) with the DRR of --volume through the frame's C-arm pose, by gradient
correlation, and detects rigid patient motion: one linearised 2-D/3-D alignment step on the frame
reduced to --check-size pixels; the patient has moved when the motion it finds shifts the
volume's projection by --threshold-mm or more at the isocentre plane (averaged over points spread
through the volume). A translation along a view's central ray does not shift that view's overlay
and is hardly visible in it; --second-carm/--second-frame add a view at another angle, which sees
it. --estimate computes the rigid correction (Gauss-Newton over a 64-128-256 px pyramid).
The volume's world is the C-arm's (a 3DRA); for a CT or MR registered to the 3DRA, give that
registration as --registration T.json (movingFromFixed, fixed = the 3DRA), and the correction
printed is the registration that follows the patient. --attenuation hu (CT in HU, default) or mu
(values proportional to attenuation: a 3DRA or any volume whose values grow with density).
Prints {"moved", "verdict", "similarity", "displacement_mm", "views": [...], ...} and with
--estimate also "moving_from_fixed" (T.json convention), "confidence", "estimate_verdict";
--out T.json writes the correction as a transform file stamped with that verdict. Exit 3 when the
check is inconclusive (the frame does not resemble the DRR) or the correction is not confirmed.)";

struct MotionCheckArgs {
  std::string volume, carm, frame, secondCarm, secondFrame, registration, out, calibration, attenuation = "hu", device;
  bool estimate = false;
  int checkSizePx = 128;
  double thresholdMm = 0.5, stepMm = 2.0;
};

motion::MotionView readView(const std::string& carm, const std::string& frame, const std::string& calibration,
                            const char* carmOption, const char* frameOption) {
  motion::MotionView v;
  const CarmSetup setup = loadCarmSetup("motion-check", carm, calibration);
  v.pose = setup.pose;
  v.calibration = setup.calibration;
  io::ImageLimits limits;
  limits.maxWidthPx = v.pose.detectorWidthPx;
  limits.maxHeightPx = v.pose.detectorHeightPx;
  limits.reason = std::string("the detector of ") + carmOption + " '" + carm + "'";
  auto image = io::readImage(frame, limits);
  if (!image.ok()) throw CommandError(std::string("motion-check: ") + frameOption + ": " + image.error().message);
  if (image->channels != 1)
    throw CommandError(std::string("motion-check: ") + frameOption + " '" + frame +
                       "' is a colour image; fluoroscopy frames are grey");
  if (image->width != v.pose.detectorWidthPx || image->height != v.pose.detectorHeightPx)
    throw CommandError(std::string("motion-check: ") + frameOption + " '" + frame + "' is " +
                       std::to_string(image->width) + " x " + std::to_string(image->height) + " pixels, but the detector of " +
                       carmOption + " '" + carm + "' is " + std::to_string(v.pose.detectorWidthPx) + " x " +
                       std::to_string(v.pose.detectorHeightPx));
  v.frame = std::move(image).value();
  return v;
}

void runMotionCheck(const MotionCheckArgs& a) {
  if (a.secondCarm.empty() != a.secondFrame.empty())
    throw CommandError("motion-check: --second-carm and --second-frame go together (a pose without a frame, or a frame "
                       "without its pose)");
  if (a.attenuation != "hu" && a.attenuation != "mu")
    throw CommandError("motion-check: --attenuation must be hu or mu, got '" + a.attenuation + "'");
  checkOutputOption("motion-check", "--out", a.out);
  if (!a.out.empty() && !a.estimate) throw CommandError("motion-check: --out writes the correction; it needs --estimate");
  motion::MotionCheckOptions options;
  options.checkSizePx = a.checkSizePx;
  options.movedThresholdMm = a.thresholdMm;
  options.drrStepMm = a.stepMm;
  options.attenuation = a.attenuation == "mu" ? AttenuationMap{1.0, 0.0} : AttenuationMap::fromHounsfield();
  if (const Status valid = motion::validateMotionCheckOptions(options); !valid.ok())
    throw CommandError("motion-check: " + valid.error().message);

  std::vector<motion::MotionView> views{readView(a.carm, a.frame, a.calibration, "--carm", "--frame")};
  if (!a.secondCarm.empty())
    views.push_back(readView(a.secondCarm, a.secondFrame, a.calibration, "--second-carm", "--second-frame"));
  Mat4 registration(1.0);
  if (!a.registration.empty()) {
    auto r = io::readTransformFile(a.registration);
    if (!r.ok()) throw CommandError("motion-check: --registration: " + r.error().message);
    registration = *r;
  }
  auto read = io::readVolume(a.volume);
  if (!read.ok()) throw CommandError("motion-check: --volume: " + read.error().message);
  const Volume volume = motion::inCarmWorld(std::move(read).value(), registration);

  vk::ContextOptions contextOptions;
  contextOptions.device = a.device;
  auto ctx = vk::Context::create(contextOptions);
  if (!ctx.ok()) throw CommandError("motion-check: " + ctx.error().message);
  auto checker = motion::MotionChecker::create(**ctx, volume, options);
  if (!checker.ok()) throw CommandError("motion-check: " + checker.error().message);
  const motion::MotionCheckResult c = unwrap((*checker)->check(views));

  nlohmann::ordered_json out;
  out["moved"] = c.moved;
  out["verdict"] = c.verdict;
  out["similarity"] = c.similarity;
  out["displacement_mm"] = c.displacementMm;
  out["threshold_mm"] = a.thresholdMm;
  nlohmann::json viewJson = nlohmann::json::array();
  for (size_t v = 0; v < views.size(); ++v)
    viewJson.push_back({{"carm", v == 0 ? a.carm : a.secondCarm}, {"frame", v == 0 ? a.frame : a.secondFrame},
                        {"similarity", c.views[v].similarity}, {"displacement_mm", c.views[v].displacementMm},
                        {"contrast", c.views[v].contrast}});
  out["views"] = viewJson;
  out["detected_motion"] = {{"rotation_deg", motion::rotationDeg(c.patientMotion)},
                            {"translation_mm", motion::translationMm(c.patientMotion)}};
  out["check_ms"] = c.milliseconds;
  out["check_drrs"] = c.drrs;
  out["check_size_px"] = a.checkSizePx;
  out["volume"] = a.volume;
  if (!a.registration.empty()) out["registration"] = a.registration;
  out["device"] = (*ctx)->deviceName();

  std::string failure;
  if (!c.conclusive) failure = "the check is " + c.verdict;
  if (a.estimate) {
    const motion::MotionEstimate e = unwrap((*checker)->estimate(views, {}));
    // The registration that follows the patient: a point now at X was at patientMotion^-1 X.
    const Mat4 followed = registration * e.movingFromFixed;
    out["moving_from_fixed"] = matrixJson(followed);
    out["confidence"] = e.confidence;
    out["estimate_verdict"] = e.verdict;
    out["correction"] = {{"rotation_deg", motion::rotationDeg(e.patientMotion)},
                         {"translation_mm", motion::translationMm(e.patientMotion)},
                         {"similarity_before", e.similarityBefore}, {"similarity_after", e.similarityAfter},
                         {"standard_error", e.standardError}, {"weak_directions", e.weakDirections},
                         {"iterations", e.iterations}, {"drrs", e.drrs}, {"converged", e.converged},
                         {"ms", e.milliseconds}};
    if (!a.out.empty()) {
      check(io::writeTransformFile(followed, a.out, {{"verdict", e.verdict}, {"confidence", e.confidence},
                                                     {"source", "angiofuse motion-check --estimate"}}));
      out["out"] = a.out;
    }
    if (e.verdict != "confirmed" && failure.empty()) failure = "the correction is not confirmed: " + e.verdict;
  }
  printResult(nlohmann::json(out));
  if (!failure.empty()) throw CommandError("motion-check: " + failure, kNotTrustworthyExit);
}

}  // namespace

void registerMotionCheckCommand(CLI::App& app) {
  auto a = std::make_shared<MotionCheckArgs>();
  CLI::App* cmd = app.add_subcommand("motion-check", "has the patient moved? a fluoroscopy frame against the DRR of the registered volume");
  cmd->footer(kMotionCheckHelp);
  cmd->add_option("--volume", a->volume, "the registered CT or 3DRA volume")->required();
  cmd->add_option("--carm", a->carm, "C-arm pose of the frame, POSE.json")->required();
  cmd->add_option("--frame", a->frame, "the fluoroscopy frame, 8- or 16-bit grey PNG/TIFF")->required();
  cmd->add_option("--second-carm", a->secondCarm, "pose of a second view at another angle");
  cmd->add_option("--second-frame", a->secondFrame, "the second view's frame");
  cmd->add_flag("--estimate", a->estimate, "also compute the rigid correction (2-D/3-D registration)");
  cmd->add_option("--out", a->out, "with --estimate: write the correction as T.json (movingFromFixed)");
  cmd->add_option("--registration", a->registration, "movingFromFixed of the volume to the C-arm world (T.json)");
  cmd->add_option("--threshold-mm", a->thresholdMm, "projection shift at the isocentre that counts as moved (default 0.5)")
      ->check(inRange(motion::kMovedThresholdMmRange));
  cmd->add_option("--check-size", a->checkSizePx, "longer side of the analysed image, px (default 128)")
      ->check(inRange(motion::kCheckSizePxRange));
  cmd->add_option("--step-mm", a->stepMm, "DRR sample spacing, mm (default 2)")->check(inRange(motion::kMotionDrrStepMmRange));
  cmd->add_option("--attenuation", a->attenuation, "hu (CT, default) or mu (values proportional to attenuation)");
  cmd->add_option("--calibration", a->calibration, "calibration table (default: the pose file's, else ideal)");
  cmd->add_option("--device", a->device, "Vulkan device name substring or index");
  cmd->callback([a]() { runMotionCheck(*a); });
}

}  // namespace af::app

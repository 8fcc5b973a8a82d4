// angiofuse pick: point picking by accumulated opacity (seed 002, angioscopy/picking.h) along the
// ray from --eye along --dir, and with --ruler-dir a ruler to a second picked point.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "angioscopy/opacity_field.h"
#include "angioscopy/picking.h"
#include "angioscopy/ruler.h"
#include "apps/angiofuse/commands.h"
#include "apps/cli/cli_values.h"
#include "apps/angiofuse/endoscope_options.h"
#include "apps/angiofuse/json_output.h"
#include "io/volume_reader.h"

namespace af::app {

namespace {

constexpr const char* kPickHelp = R"(Traces the ray from --eye along --dir front to back through VOLUME classified by the transfer
function (default: the volume's angioscopy preset) and stops where the accumulated opacity first
exceeds --opacity-threshold; samples whose own opacity is below --sample-threshold count as zero.
The point is where the opacity crosses the threshold inside the last segment (exact for the
sampled field). With the angioscopy preset a threshold of 0.3 lands within 0.1 mm of the
half-maximum wall (engine/angioscopy/picking.h). --ruler-dir X Y Z picks a second point along another ray from the same eye
and reports the distance between the two in mm. A ray that reaches no wall prints "hit": false
(exit 0). Prints {"hit", "point_mm", "distance_mm", "accumulated_opacity", "value", "normal",
"samples", "tf", ...}.)";

struct PickArgs {
  std::string in, tf;
  EndoscopeCameraArgs camera;
  std::vector<double> rulerDir;
  angioscopy::PickSettings settings;
};

nlohmann::ordered_json pickJson(const angioscopy::PickResult& p) {
  nlohmann::ordered_json j;
  j["hit"] = p.hit;
  if (p.hit) {
    j["point_mm"] = vecJson(p.pointMm);
    j["distance_mm"] = p.distanceMm;
    j["value"] = p.value;
    j["normal"] = vecJson(p.normal);
  }
  j["accumulated_opacity"] = p.accumulatedOpacity;
  j["samples"] = p.samples;
  return j;
}

void runPick(const PickArgs& a) {
  auto volume = io::readVolume(a.in);
  if (!volume.ok()) throw CommandError("pick: --in: " + volume.error().message);
  const geometry::PinholeParams p = makeEndoscopeParams("pick", a.camera);
  const Status valid = angioscopy::validatePickSettings(a.settings);
  if (!valid.ok()) throw CommandError("pick: " + valid.error().message);
  const render::TransferPreset tf = loadAngioscopyTf("pick", a.tf, *volume);
  const angioscopy::OpacityField field = unwrap(angioscopy::OpacityField::create(*volume, tf.transferFunction));
  const angioscopy::PickResult hit = unwrap(angioscopy::pickAlongRay(field, p.eyeMm, p.direction, 0.0, a.settings));
  nlohmann::ordered_json r = pickJson(hit);
  r["eye_mm"] = vecJson(p.eyeMm);
  r["dir"] = vecJson(glm::normalize(p.direction));
  r["opacity_threshold"] = a.settings.opacityThreshold;
  r["sample_threshold"] = a.settings.sampleOpacityThreshold;
  r["tf"] = tf.name;
  if (!a.rulerDir.empty()) {
    EndoscopeCameraArgs second = a.camera;
    second.dir = a.rulerDir;
    const geometry::PinholeParams q = makeEndoscopeParams("pick (--ruler-dir)", second);
    auto ruler = angioscopy::Ruler::create(field, a.settings, {p.eyeMm, glm::normalize(p.direction)}, 0.0,
                                           {q.eyeMm, glm::normalize(q.direction)}, 0.0);
    nlohmann::ordered_json rj;
    if (ruler.ok()) {
      rj["length_mm"] = ruler->lengthMm();
      rj["end_mm"] = vecJson(ruler->end(1).pick.pointMm);
    } else {
      rj["error"] = ruler.error().message;
    }
    r["ruler"] = rj;
  }
  printResult(nlohmann::json(r));
}

}  // namespace

void registerPickCommand(CLI::App& app) {
  auto a = std::make_shared<PickArgs>();
  CLI::App* cmd = app.add_subcommand("pick", "pick the first wall point along a ray by accumulated opacity (and rulers)");
  cmd->footer(kPickHelp);
  cmd->add_option("--in", a->in, "volume (NIfTI, DICOM folder, raw + JSON)")->required();
  addEndoscopeCameraOptions(cmd, a->camera, false);
  addAngioscopyTfOption(cmd, a->tf);
  cmd->add_option("--opacity-threshold", a->settings.opacityThreshold, "stop where the accumulated opacity exceeds this, (0, 1)")
      ->required()
      ->check(inRange(angioscopy::kPickOpacityThresholdRange));
  cmd->add_option("--sample-threshold", a->settings.sampleOpacityThreshold,
                  "samples whose own opacity is below this count as zero, [0, 1) (default 0)")
      ->check(inRange(angioscopy::kPickSampleThresholdRange));
  cmd->add_option("--step-mm", a->settings.stepMm, "sample spacing, mm (default: an eighth of the smallest voxel spacing)")
      ->check(inRange(angioscopy::kPickStepMmRange));
  cmd->add_option("--max-distance-mm", a->settings.maxDistanceMm, "give up beyond this distance, mm (default 1e4)")
      ->check(inRange(angioscopy::kPickMaxDistanceMmRange));
  cmd->add_option("--ruler-dir", a->rulerDir, "a second ray X Y Z from the same eye: report the ruler between the two points")
      ->expected(3);
  cmd->callback([a]() { runPick(*a); });
}

}  // namespace af::app

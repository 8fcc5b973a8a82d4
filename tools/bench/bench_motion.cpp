// The patient-motion check (issue 15, part 2) on simulated fluoroscopy: the CT head phantom moved
// by known rigid motions, frames from the fluoroscopy simulator (guidewire, quantum noise) at
// 512 x 512, checked and corrected against the DRR of the unmoved phantom.
//   build/tools/bench/bench_motion [--cases N] [--still N] [--seed S] [--size 128|256]
//                                  [--no-estimate] [--check-size PX]
// Prints one JSON object: per case the true motion, the check's verdict and time, the single-
// and two-view corrections' projection and 3-D errors; and the detection rates.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "fluoro/fluoro_simulator.h"
#include "io/transform_json.h"
#include "motion/motion_check.h"
#include "sim/phantom.h"
#include "vk/context.h"

using namespace af;

namespace {

template <typename T>
T must(Result<T> r, const char* what) {
  if (!r.ok()) {
    std::fprintf(stderr, "bench_motion: %s: %s\n", what, r.error().message.c_str());
    std::exit(1);
  }
  return std::move(r).value();
}

geometry::CarmPose viewPose(double primaryDeg, int px) {
  geometry::CarmPose p;
  p.primaryDeg = primaryDeg;
  p.detectorWidthPx = p.detectorHeightPx = px;
  p.pixelPitchMm = Vec2(0.3 * 1024.0 / px);
  return p;
}

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Vec3 v(n(rng), n(rng), n(rng));
  return glm::normalize(v);
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 60, still = 40, size = 128, checkSize = 128;
  uint64_t seed = 7;
  bool estimate = true;
  std::string motionFile;  // one case: this T.json as the patient's motion
  motion::MotionEstimateOptions eo;
  for (int i = 1; i < argc; ++i) {
    auto next = [&]() { return i + 1 < argc ? argv[++i] : "0"; };
    if (!std::strcmp(argv[i], "--cases")) cases = std::atoi(next());
    else if (!std::strcmp(argv[i], "--still")) still = std::atoi(next());
    else if (!std::strcmp(argv[i], "--seed")) seed = uint64_t(std::atoll(next()));
    else if (!std::strcmp(argv[i], "--size")) size = std::atoi(next());
    else if (!std::strcmp(argv[i], "--check-size")) checkSize = std::atoi(next());
    else if (!std::strcmp(argv[i], "--no-estimate")) estimate = false;
    else if (!std::strcmp(argv[i], "--levels")) {
      eo.levelSizesPx.clear();
      for (std::string list = next(); !list.empty();) {
        const size_t comma = list.find(',');
        eo.levelSizesPx.push_back(std::atoi(list.substr(0, comma).c_str()));
        list = comma == std::string::npos ? "" : list.substr(comma + 1);
      }
    }
    else if (!std::strcmp(argv[i], "--motion-file")) motionFile = next(), cases = 1, still = 0;
    else {
      std::fprintf(stderr, "bench_motion: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  auto ctx = must(vk::Context::create({}), "Vulkan");
  sim::PhantomOptions po;
  po.kind = sim::PhantomKind::Ct;
  po.size = size;
  const sim::Phantom ct = must(sim::generatePhantom(po), "phantom");
  const fluoro::GuidewirePath path = fluoro::transformPath(
      must(fluoro::guidewirePathTo(ct.anatomy.vessels, fluoro::VesselTarget::AvmFeeder), "path"), ct.movingFromFixed);
  const geometry::CarmPose ap = viewPose(0.0, 512), lateral = viewPose(90.0, 512);

  motion::MotionCheckOptions co;
  co.checkSizePx = checkSize;
  auto checker = must(motion::MotionChecker::create(*ctx, ct.volume, co), "checker");
  Vec3 lo, hi;
  ct.volume.worldBounds(lo, hi);
  const Vec3 centre = 0.5 * (lo + hi);

  // Frames of the phantom moved by `motion` (a point at X is now at motion * X).
  auto framesOf = [&](const Mat4& motion, uint64_t noiseSeed, int frameIndex) {
    const fluoro::MovedPatient moved = fluoro::movePatient(ct.volume, path, motion);
    fluoro::FluoroSimulatorOptions fo;
    fo.frameCount = 64;
    fo.seed = noiseSeed;
    fo.wireStartMm = 0.5 * path.lengthMm();
    std::vector<motion::MotionView> views;
    for (const geometry::CarmPose& pose : {ap, lateral}) {
      auto sim = must(fluoro::FluoroSimulator::create(*ctx, moved.volume, moved.path,
                                                      fluoro::fixedPose(pose), std::nullopt, fo),
                      "simulator");
      views.push_back({pose, std::nullopt, must(sim->simulate(frameIndex), "frame").frame.image});
    }
    return views;
  };

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> magnitude(0.5, 10.0);
  nlohmann::json rows = nlohmann::json::array();
  int detected = 0, large = 0, falseAlarms = 0, detectedVisible = 0, visible = 0;
  const geometry::CarmGeometry apGeometry = must(geometry::computeCarmGeometry(ap), "geometry");
  for (int c = 0; c < cases + still; ++c) {
    const bool isStill = c >= cases;
    const int kind = c % 3;  // 0 translation, 1 rotation, 2 both
    const double t = isStill || kind == 1 ? 0.0 : magnitude(rng);
    const double r = isStill || kind == 0 ? 0.0 : magnitude(rng);
    const Vec3 tDir = randomUnit(rng), rAxis = randomUnit(rng);
    const Mat4 truth = !motionFile.empty() ? must(io::readTransformFile(motionFile), "--motion-file") : glm::translate(Mat4(1.0), centre + t * tDir) * rigidFromRotationVector(degToRad(r) * rAxis, Vec3(0.0)) *
                       glm::translate(Mat4(1.0), -centre);
    const auto views = framesOf(truth, seed * 1000 + uint64_t(c), c % 64);
    const auto check = must(checker->check({views[0]}), "check");
    const auto checkBoth = must(checker->check(views), "check, two views");
    const double truePdMm = checker->projectionErrorMm(apGeometry, truth, Mat4(1.0));
    nlohmann::json truthRows = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) truthRows.push_back({truth[0][i], truth[1][i], truth[2][i], truth[3][i]});
    nlohmann::json row = {{"translation_mm", t}, {"rotation_deg", r}, {"patient_motion", truthRows}, {"true_projection_shift_mm", truePdMm},
                          {"true_3d_shift_mm", checker->targetErrorMm(truth, Mat4(1.0))},
                          {"check", {{"moved", check.moved}, {"verdict", check.verdict}, {"similarity", check.similarity},
                                     {"displacement_mm", check.displacementMm}, {"ms", check.milliseconds}, {"drrs", check.drrs}}},
                          {"check_two_views", {{"moved", checkBoth.moved}, {"displacement_mm", checkBoth.displacementMm},
                                               {"ms", checkBoth.milliseconds}}}};
    if (isStill) falseAlarms += check.moved;
    else {
      if (t >= 1.0 || r >= 1.0) large += 1, detected += check.moved;
      if (truePdMm >= 1.0) visible += 1, detectedVisible += check.moved;
    }
    if (estimate && !isStill) {
      row["similarity_at_truth_256"] = must(checker->similarityAt(views, truth, 256), "similarity");
      const auto one = must(checker->estimate({views[0]}, eo), "estimate");
      row["similarity_after_256"] = {one.similarityAfter[0]};
      const auto two = must(checker->estimate(views, eo), "estimate, two views");
      row["estimate_one_view"] = {{"projection_error_mm", checker->projectionErrorMm(apGeometry, truth, one.patientMotion)},
                                  {"error_3d_mm", checker->targetErrorMm(truth, one.patientMotion)},
                                  {"verdict", one.verdict}, {"confidence", one.confidence}, {"ms", one.milliseconds},
                                  {"iterations", one.iterations}, {"drrs", one.drrs}};
      row["estimate_two_views"] = {{"projection_error_mm", checker->projectionErrorMm(apGeometry, truth, two.patientMotion)},
                                   {"error_3d_mm", checker->targetErrorMm(truth, two.patientMotion)},
                                   {"verdict", two.verdict}, {"confidence", two.confidence}, {"ms", two.milliseconds},
                                   {"similarity_after", two.similarityAfter}};
    }
    rows.push_back(row);
    std::fprintf(stderr, "%s\n", row.dump().c_str());
  }
  nlohmann::json out = {{"device", ctx->deviceName()}, {"phantom_size", size}, {"frame_px", 512}, {"check_size_px", checkSize}, {"levels_px", eo.levelSizesPx},
                        {"cases", rows},
                        {"detected_of_1mm_or_1deg", {detected, large}},
                        {"detected_of_visible_1mm", {detectedVisible, visible}},
                        {"false_alarms_of_still", {falseAlarms, still}}};
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}

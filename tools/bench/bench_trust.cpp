// Issue 15's many-start benchmark: vessel-only volumes registered to a whole-head MR, from
// random starts up to 20 degrees / 15 mm away, scored by mean target error (correct < 2 mm)
// and by the verdict (every incorrect result must be flagged). Prints one JSON object.
//   bench_trust --case phantom   3DRA-like vessel-only phantom (sim/vessel_only.h, 100 mm field
//                                of view) against the MR phantom of the same head under a known
//                                rigid transform
//   bench_trust --case ct|mr     the whole-head pairs (3DRA phantom against the CT or MR phantom),
//                                whose capture range of 25 degrees / 35 mm must be kept
//   bench_trust --case stroke-full  stroke_T2 against stroke_T1, both whole (real accuracy kept)
//   bench_trust --case stroke    real: stroke_T2 with everything but its brightest voxels
//                                masked to zero, against the whole stroke_T1 (truth: identity)
//   --starts N --max-deg D --max-mm T --seed S --angio-size N --mr-size N
//   --plain   the registration as it was before issue 15 (no masks, no global search, inside-only MI)
//   --no-search / --no-all-samples / --no-masks   one of those parts off; --metric mi|nmi
//   --identity-start   start every run at the identity (the unit tests' set-up), sampling seed per run
//   --cpu     no Vulkan device at all (the CPU path)
//   --device-metric  the metric on the Vulkan device even when it is a CPU device (the automatic
//                choice there is the CPU path; RegistrationOptions::metricBackend)
//   --write DIR  also writes fixed.nii.gz, moving.nii.gz and, per start, the start as an ITK
//                transform (start_K.tfm) and the truth's target points (tools/bench/elastix_trust.sh)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "io/itk_transform.h"
#include "io/nifti_writer.h"
#include "io/volume_reader.h"
#include "registration/registration.h"
#include "registration/target_error.h"
#include "sim/phantom.h"
#include "sim/vessel_only.h"
#include "vk/context.h"

using namespace af;
using namespace af::registration;
using nlohmann::json;

namespace {
struct Args {
  std::string kase = "phantom", data = "../shared/data", write;
  int starts = 40, angioSize = 192, mrSize = 128;
  double maxDeg = 20.0, maxMm = 15.0;
  uint32_t seed = 1;
  bool plain = false, cpu = false, deviceMetric = false, noSearch = false, noAllSamples = false, noMasks = false, identityStart = false;
  std::string metric = "mi";
};

[[noreturn]] void die(const std::string& m) {
  std::fprintf(stderr, "bench_trust: %s\n", m.c_str());
  std::exit(1);
}

// The brightest `fraction` of the voxels keep their value, the rest become 0.
Volume keepBrightest(const Volume& v, double fraction) {
  std::vector<double> values(size_t(v.voxelCount()));
  for (int64_t i = 0; i < v.voxelCount(); ++i) values[size_t(i)] = v.storedAt(i);
  std::vector<double> sorted = values;
  const size_t k = size_t(double(sorted.size()) * (1.0 - fraction));
  std::nth_element(sorted.begin(), sorted.begin() + long(k), sorted.end());
  const double threshold = sorted[k];
  Volume out = v;
  for (int64_t i = 0; i < v.voxelCount(); ++i) out.setStored(i, values[size_t(i)] >= threshold ? values[size_t(i)] : 0.0);
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string { if (i + 1 >= argc) die("missing value for " + k); return argv[++i]; };
    if (k == "--case") a.kase = next();
    else if (k == "--data") a.data = next();
    else if (k == "--write") a.write = next();
    else if (k == "--starts") a.starts = std::stoi(next());
    else if (k == "--angio-size") a.angioSize = std::stoi(next());
    else if (k == "--mr-size") a.mrSize = std::stoi(next());
    else if (k == "--max-deg") a.maxDeg = std::stod(next());
    else if (k == "--max-mm") a.maxMm = std::stod(next());
    else if (k == "--seed") a.seed = uint32_t(std::stoul(next()));
    else if (k == "--plain") a.plain = true;
    else if (k == "--cpu") a.cpu = true;
    else if (k == "--device-metric") a.deviceMetric = true;
    else if (k == "--no-search") a.noSearch = true;
    else if (k == "--no-all-samples") a.noAllSamples = true;
    else if (k == "--no-masks") a.noMasks = true;
    else if (k == "--identity-start") a.identityStart = true;  // every start at the identity (the tests' set-up)
    else if (k == "--metric") a.metric = next();
    else die("unknown option " + k);
  }
  Volume fixed, moving;
  Mat4 truth(1.0);
  if (a.kase == "phantom" || a.kase == "ct" || a.kase == "mr") {
    // The 3DRA phantom (vessel-only for "phantom", whole for the capture cases whose range of
    // 25 degrees / 35 mm must be kept) against the MR or CT phantom of the same head.
    truth = rigidFromRotationVector(glm::normalize(Vec3(0.3, -0.5, 0.8)) * degToRad(8.0),
                                    glm::normalize(Vec3(0.6, 0.7, -0.4)) * 10.0);
    sim::PhantomOptions po;
    po.kind = sim::PhantomKind::Angio;
    po.size = a.angioSize;
    auto angio = sim::generatePhantom(po);
    if (!angio.ok()) die(angio.error().message);
    if (a.kase == "phantom") {
      auto vessels = sim::vesselOnlyVolume(*angio, 100.0);
      if (!vessels.ok()) die(vessels.error().message);
      fixed = std::move(vessels).value();
    } else {
      fixed = std::move(angio->volume);
    }
    po.kind = a.kase == "ct" ? sim::PhantomKind::Ct : sim::PhantomKind::Mr;
    po.size = a.mrSize;
    po.movingFromFixed = truth;
    auto other = sim::generatePhantom(po);
    if (!other.ok()) die(other.error().message);
    moving = std::move(other->volume);
  } else if (a.kase == "stroke-full") {
    auto t1 = io::readVolume(a.data + "/stroke_T1.nii.gz"), t2 = io::readVolume(a.data + "/stroke_T2.nii.gz");
    if (!t1.ok() || !t2.ok()) die((!t1.ok() ? t1.error() : t2.error()).message);
    fixed = std::move(t2).value();
    moving = std::move(t1).value();
  } else if (a.kase == "stroke") {
    auto t1 = io::readVolume(a.data + "/stroke_T1.nii.gz"), t2 = io::readVolume(a.data + "/stroke_T2.nii.gz");
    if (!t1.ok() || !t2.ok()) die((!t1.ok() ? t1.error() : t2.error()).message);
    fixed = keepBrightest(*t2, 0.02);
    moving = std::move(t1).value();
  } else {
    die("unknown --case " + a.kase);
  }
  std::unique_ptr<vk::Context> ctx;
  if (!a.cpu) {
    auto c = vk::Context::create({});
    if (!c.ok()) die(c.error().message);
    ctx = std::move(c).value();
  }
  int64_t nonZero = 0;
  for (int64_t i = 0; i < fixed.voxelCount(); ++i) nonZero += fixed.storedAt(i) != 0.0 ? 1 : 0;
  const std::vector<Vec3> points = targetPointsInFixed(fixed);
  if (!a.write.empty()) {
    if (!io::writeNifti(fixed, a.write + "/fixed.nii.gz").ok() || !io::writeNifti(moving, a.write + "/moving.nii.gz").ok())
      die("cannot write the pair to " + a.write);
    std::ofstream pts(a.write + "/points_fixed_lps.txt"), truthPts(a.write + "/points_moving_truth_lps.txt");
    pts << "point\n" << points.size() << "\n";
    for (const Vec3& p : points) {
      pts << -p.x << " " << -p.y << " " << p.z << "\n";
      const Vec3 q = transformPoint(truth, p);
      truthPts << -q.x << " " << -q.y << " " << q.z << "\n";
    }
  }

  std::mt19937 rng(a.seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec3 c = fixed.centerWorld();
  json rows = json::array();
  int correct = 0, confirmedCorrect = 0, wrongFlagged = 0, wrong = 0, wrongConfirmed = 0;
  double seconds = 0.0;
  for (int s = 0; s < a.starts; ++s) {
    // Angle and shift drawn uniformly up to the maxima, about random axes and directions.
    const double angle = a.maxDeg * unit(rng), shift = a.maxMm * unit(rng);
    const Vec3 axis(gauss(rng), gauss(rng), gauss(rng)), dir(gauss(rng), gauss(rng), gauss(rng));
    const Mat4 p = glm::translate(Mat4(1.0), c) *
                   rigidFromRotationVector(glm::normalize(axis) * degToRad(angle), glm::normalize(dir) * shift) *
                   glm::translate(Mat4(1.0), -c);
    const Mat4 start = a.identityStart ? Mat4(1.0) : truth * p;
    if (!a.write.empty()) (void)io::writeItkTransformFile(start, a.write + "/start_" + std::to_string(s) + ".tfm");
    RegistrationOptions o;
    o.initialMovingFromFixed = start;
    o.metric = a.metric == "nmi" ? MetricKind::NormalizedMutualInformation : MetricKind::MutualInformation;
    o.samplingSeed = a.identityStart ? uint32_t(1 + s) : 1;
    o.automaticMasks = !(a.plain || a.noMasks);
    if (a.deviceMetric) o.metricBackend = RegistrationOptions::MetricBackend::Device;
    o.globalSearch = !(a.plain || a.noSearch);
    if (a.plain || a.noAllSamples) o.sampleCounting = RegistrationOptions::SampleCounting::InsideOnly;
    auto r = registerRigid(fixed, moving, o, ctx.get());
    json row{{"start", s}, {"angle_deg", angle}, {"shift_mm", shift},
             {"start_tre_mm", targetRegistrationError(start, truth, points).meanMm}};
    bool ok = false, confirmed = false;
    if (r.ok()) {
      const double tre = targetRegistrationError(r->movingFromFixed, truth, points).meanMm;
      ok = tre < 2.0;
      confirmed = r->verdict.confirmed;
      seconds += r->seconds;
      const VerdictEvidence& e = r->evidence;
      row.update({{"tre_mm", tre}, {"confirmed", confirmed}, {"verdict", r->verdict.reason},
                  {"confidence", r->verdict.confidence}, {"seconds", r->seconds}, {"peak_drop", e.peakDrop},
                  {"runner_up_gap", e.runnerUpGap}, {"runner_up_mm", e.runnerUpDistanceMm},
                  {"overlap", e.overlapFraction}, {"shared", e.sharedInformation}, {"converged", e.converged},
                  {"beyond", e.beyondSearch}, {"evaluations", r->evaluations}});
      json levels = json::array();
      for (const LevelReport& l : r->levels)
        levels.push_back({{"level", l.level}, {"backend", l.backend}, {"samples", l.samples},
                          {"evaluations", l.evaluations}, {"seconds", l.seconds}});
      row["levels"] = levels;
      row["search_poses"] = r->searchPoses;
    } else {
      row["error"] = r.error().message;
    }
    correct += ok ? 1 : 0;
    confirmedCorrect += ok && confirmed ? 1 : 0;
    wrong += ok ? 0 : 1;
    wrongFlagged += !ok && !confirmed ? 1 : 0;
    wrongConfirmed += !ok && confirmed ? 1 : 0;
    std::fprintf(stderr, "%s\n", row.dump().c_str());
    rows.push_back(row);
  }
  json out{{"case", a.kase}, {"plain", a.plain}, {"backend", a.cpu ? "cpu" : ctx->deviceName()},
           {"fixed_dims", {fixed.dims().x, fixed.dims().y, fixed.dims().z}},
           {"fixed_spacing_mm", {fixed.spacingMm().x, fixed.spacingMm().y, fixed.spacingMm().z}},
           {"fixed_nonzero_fraction", double(nonZero) / double(fixed.voxelCount())},
           {"moving_dims", {moving.dims().x, moving.dims().y, moving.dims().z}},
           {"starts", a.starts}, {"max_deg", a.maxDeg}, {"max_mm", a.maxMm},
           {"correct", correct}, {"correct_rate", double(correct) / a.starts},
           {"correct_and_confirmed", confirmedCorrect}, {"wrong", wrong}, {"wrong_flagged", wrongFlagged},
           {"wrong_confirmed", wrongConfirmed}, {"mean_seconds", seconds / std::max(1, a.starts)}, {"runs", rows}};
  std::printf("%s\n", out.dump(2).c_str());
  return wrongConfirmed == 0 ? 0 : 4;
}

// Benchmark of rigid MI registration on the current Vulkan device (lavapipe here) with the
// seed-size phantom pair: a 256^3 3DRA-like fixed volume and a 256 x 256 x 198 CT-like (or
// MR-like) moving volume under a known movingFromFixed. Prints one JSON object.
//   bench_registration --mode eval      one full-grid MI evaluation, GPU against the CPU reference
//   bench_registration --mode register  the seed-size registration (TRE, seconds, evaluations)
//   bench_registration --mode sweep     time against error over samples, bins and pyramid depth
//   bench_registration --mode accuracy  time against error of the symmetric metric and the polish
//   bench_registration --mode capture   success rate (mean TRE < 1 mm) over perturbation size
//   bench_registration --mode write --out DIR   the pair as NIfTI + truth + TRE points (elastix_rigid.sh)
// Common options: --size N (largest grid dimension, default 256), --kind ct|mr, --trials N,
// --angle DEG --shift MM (the known transform, default 8 / 10), --seed S.
//   --metric auto|device (where the metric runs: RegistrationOptions::metricBackend),
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/timing.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "registration/cpu_metric.h"
#include "registration/fast_cpu_metric.h"
#include "registration/gpu_metric.h"
#include "registration/registration.h"
#include "registration/rigid_parameters.h"
#include "registration/target_error.h"
#include "sim/phantom.h"
#include "vk/context.h"

using namespace af;
using namespace af::registration;
using nlohmann::json;

namespace {

struct Args {
  std::string mode = "register", kind = "ct", out;
  std::string data = "../shared/data";  // --kind stroke reads stroke_T1 (fixed) and stroke_T2 (moving)
  int size = 256, trials = 6;
  double angleDeg = 8.0, shiftMm = 10.0;
  uint32_t seed = 1;
  // --metric auto|device: RegistrationOptions::metricBackend (auto: the CPU path on a CPU device)
  RegistrationOptions::MetricBackend metricBackend = RegistrationOptions::MetricBackend::Auto;
};

Mat4 rigid(const Vec3& axis, double angleDeg, const Vec3& direction, double shiftMm) {
  return rigidFromRotationVector(glm::normalize(axis) * degToRad(angleDeg), glm::normalize(direction) * shiftMm);
}

sim::Phantom phantom(sim::PhantomKind kind, int size, const Mat4& movingFromFixed) {
  sim::PhantomOptions o;
  o.kind = kind;
  o.size = size;
  o.movingFromFixed = movingFromFixed;
  auto p = sim::generatePhantom(o);
  if (!p.ok()) {
    std::fprintf(stderr, "phantom: %s\n", p.error().message.c_str());
    std::exit(1);
  }
  return std::move(p).value();
}

json registrationJson(const Result<RegistrationResult>& r, const Mat4& truth, const std::vector<Vec3>& points) {
  json j;
  if (!r.ok()) {
    j["error"] = r.error().message;
    return j;
  }
  const TargetError e = targetRegistrationError(r->movingFromFixed, truth, points);
  j["tre_mean_mm"] = e.meanMm;
  j["tre_max_mm"] = e.maxMm;
  j["seconds"] = r->seconds;
  j["evaluations"] = r->evaluations;
  j["converged"] = r->converged;
  j["value"] = r->value;
  j["shared_information"] = r->sharedInformation;
  j["prealignment"] = r->preAlignmentUsed;
  json levels = json::array();
  for (const LevelReport& l : r->levels)
    levels.push_back({{"level", l.level}, {"samples", l.samples}, {"stride", l.strideVoxels},
                      {"evaluations", l.evaluations}, {"iterations", l.iterations}, {"seconds", l.seconds},
                      {"converged", l.converged}, {"polish", l.polish}});
  j["levels"] = levels;
  return j;
}

// Wall and process CPU time (all threads, lavapipe's included) of one evaluation, minimum
// over repeats. On a machine shared with other work the wall time is inflated; the CPU time
// divided by the threads used is the quiet-machine estimate that we compare between paths.
struct EvalTiming {
  double wallMs = 1e300, cpuMs = 1e300;
  Result<MetricValue> value = makeError(ErrorCode::InvalidArgument, "not run");
};
EvalTiming timeEvaluator(MetricEvaluator& e, const Mat4& t, int repeat) {
  EvalTiming r;
  r.value = e.evaluate(t, MetricKind::MutualInformation);  // warm-up
  for (int i = 0; i < repeat; ++i) {
    const double c0 = processCpuMilliseconds();
    const auto t0 = std::chrono::steady_clock::now();
    r.value = e.evaluate(t, MetricKind::MutualInformation);
    r.wallMs = std::min(r.wallMs, millisecondsSince(t0));
    r.cpuMs = std::min(r.cpuMs, processCpuMilliseconds() - c0);
  }
  return r;
}

json benchEval(const vk::Context& ctx, const sim::Phantom& fixed, const sim::Phantom& moving, int repeat) {
  HistogramSpec spec;
  spec.bins = 64;
  spec.fixedRange = fixed.volume.valueRange();
  spec.movingRange = moving.volume.valueRange();
  auto level = makeMetricLevel(fixed.volume, moving.volume, spec, 0, 1).value();
  auto gpu = GpuMetricEvaluator::create(ctx, level).value();
  FastCpuMetricEvaluator fast(level);
  CpuMetricEvaluator reference(level);
  const Mat4 t = moving.movingFromFixed;
  const double samples = double(level->lattice.count());
  json j;
  j["samples"] = level->lattice.count();
  j["bins"] = spec.bins;
  j["workgroups"] = gpu->groups();
  j["cpu_threads"] = std::thread::hardware_concurrency();
  j["timing_note"] = "minimum over repeats; cpu_ms is process CPU time over all threads";
  const EvalTiming ref = timeEvaluator(reference, t, 1);
  for (int round = 0; round < 2; ++round) {  // interleaved so both paths see similar load
    const EvalTiming g = timeEvaluator(*gpu, t, repeat);
    const EvalTiming c = timeEvaluator(fast, t, repeat);
    const std::string tag = "round" + std::to_string(round);
    j[tag] = {{"gpu_wall_ms", g.wallMs}, {"gpu_cpu_ms", g.cpuMs},
              {"gpu_msamples_per_s_wall", samples / g.wallMs * 1e-3},
              {"gpu_msamples_per_s_per_2_cores", samples / (g.cpuMs / 2.0) * 1e-3},
              {"fast_cpu_wall_ms", c.wallMs}, {"fast_cpu_cpu_ms", c.cpuMs},
              {"fast_cpu_msamples_per_s_per_2_cores", samples / (c.cpuMs / 2.0) * 1e-3},
              {"gpu_rate_over_fast_cpu_rate", c.cpuMs / g.cpuMs}};
    if (g.value.ok() && c.value.ok() && ref.value.ok()) {
      j["mi_gpu"] = g.value->value;
      j["mi_fast_cpu"] = c.value->value;
      j["mi_reference"] = ref.value->value;
      j["gpu_relative_difference"] = std::abs(g.value->value - ref.value->value) / ref.value->value;
      j["fast_cpu_relative_difference"] = std::abs(c.value->value - ref.value->value) / ref.value->value;
      j["overlap"] = g.value->overlapFraction;
    }
  }
  j["reference_double_wall_ms"] = ref.wallMs;
  j["reference_double_cpu_ms"] = ref.cpuMs;
  return j;
}

// The elastix side (tools/bench/elastix_rigid.sh): the pair as NIfTI, the truth, and the TRE
// points in ITK's LPS convention (elastix reads NIfTI into LPS physical space).
void writePair(const sim::Phantom& fixed, const sim::Phantom& moving, const std::vector<Vec3>& points,
               const std::string& dir) {
  if (!io::writeVolume(fixed.volume, dir + "/fixed.nii.gz").ok() ||
      !io::writeVolume(moving.volume, dir + "/moving.nii.gz").ok() ||
      !io::writeTransformFile(moving.movingFromFixed, dir + "/truth.json").ok()) {
    std::fprintf(stderr, "writing to %s failed\n", dir.c_str());
    std::exit(1);
  }
  std::ofstream lps(dir + "/tre_points_fixed_lps.txt"), truth(dir + "/tre_points_moving_truth_lps.txt");
  lps << "point\n" << points.size() << "\n";
  for (const Vec3& p : points) {
    const Vec3 q = transformPoint(moving.movingFromFixed, p);
    lps << -p.x << " " << -p.y << " " << p.z << "\n";
    truth << -q.x << " " << -q.y << " " << q.z << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--mode") a.mode = v;
    else if (k == "--kind") a.kind = v;
    else if (k == "--out") a.out = v;
    else if (k == "--data") a.data = v;
    else if (k == "--size") a.size = std::atoi(v.c_str());
    else if (k == "--trials") a.trials = std::atoi(v.c_str());
    else if (k == "--angle") a.angleDeg = std::atof(v.c_str());
    else if (k == "--shift") a.shiftMm = std::atof(v.c_str());
    else if (k == "--seed") a.seed = uint32_t(std::atoi(v.c_str()));
    else if (k == "--metric" && (v == "auto" || v == "device"))
      a.metricBackend = v == "device" ? RegistrationOptions::MetricBackend::Device : RegistrationOptions::MetricBackend::Auto;
    else { std::fprintf(stderr, "unknown option %s\n", k.c_str()); return 2; }
  }
  const sim::PhantomKind kind = a.kind == "mr" ? sim::PhantomKind::Mr : sim::PhantomKind::Ct;
  const Mat4 truth = rigid({0.3, -0.5, 0.8}, a.angleDeg, {0.6, 0.7, -0.4}, a.shiftMm);
  const sim::Phantom fixed = phantom(sim::PhantomKind::Angio, a.size, Mat4(1.0));
  const std::vector<Vec3> points = targetPointsInFixed(fixed.volume);
  json out;
  out["mode"] = a.mode;
  out["size"] = a.size;
  out["kind"] = a.kind;
  if (a.mode == "write") {
    const sim::Phantom moving = phantom(kind, a.size, truth);
    writePair(fixed, moving, points, a.out);
    out["out"] = a.out;
    out["points"] = points.size();
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  auto ctxResult = vk::Context::create({});
  if (!ctxResult.ok()) { std::fprintf(stderr, "%s\n", ctxResult.error().message.c_str()); return 1; }
  const vk::Context& ctx = **ctxResult;
  out["device"] = ctx.deviceName();
  RegistrationOptions base;  // every run's options start here (--metric)
  base.metricBackend = a.metricBackend;
  out["fixed_dims"] = {fixed.volume.dims().x, fixed.volume.dims().y, fixed.volume.dims().z};

  if (a.mode == "eval") {
    const sim::Phantom moving = phantom(kind, a.size, truth);
    out["eval"] = benchEval(ctx, fixed, moving, 7);
  } else if (a.mode == "register") {
    const sim::Phantom moving = phantom(kind, a.size, truth);
    out["moving_dims"] = {moving.volume.dims().x, moving.volume.dims().y, moving.volume.dims().z};
    out["truth_angle_deg"] = a.angleDeg;
    out["truth_shift_mm"] = a.shiftMm;
    RegistrationOptions o = base;
    out["result"] = registrationJson(registerRigid(fixed.volume, moving.volume, o, &ctx), truth, points);
  } else if (a.mode == "accuracy") {
    // The pair with a known transform (TRE against the truth) and the fixed volume against
    // itself from the same start (error against the identity), for each combination.
    const sim::Phantom moving = phantom(kind, a.size, truth);
    json rows = json::array();
    for (int combo = 0; combo < 4; ++combo) {
      RegistrationOptions o = base;
      o.symmetric = (combo & 1) != 0;
      o.polish = (combo & 2) != 0;
      json j = registrationJson(registerRigid(fixed.volume, moving.volume, o, &ctx), truth, points);
      RegistrationOptions self = o;
      self.preAlignment = PreAlignment::None;
      self.initialMovingFromFixed = truth;  // the same start error as the pair's identity start
      json s = registrationJson(registerRigid(fixed.volume, fixed.volume, self, &ctx), Mat4(1.0), points);
      j["symmetric"] = o.symmetric;
      j["polish"] = o.polish;
      j["self"] = s;
      rows.push_back(j);
      std::fprintf(stderr, "%s\n", j.dump().c_str());
    }
    out["runs"] = rows;
  } else if (a.mode == "sweep") {
    const sim::Phantom moving = phantom(kind, a.size, truth);
    json rows = json::array();
    auto run = [&](const char* what, const RegistrationOptions& o) {
      json j = registrationJson(registerRigid(fixed.volume, moving.volume, o, &ctx), truth, points);
      j["vary"] = what;
      j["samples_per_level"] = o.maxSamplesPerLevel;
      j["bins"] = o.bins;
      j["levels_requested"] = o.levels;
      rows.push_back(j);
      std::fprintf(stderr, "%s\n", j.dump().c_str());
    };
    for (int64_t s : {1 << 14, 1 << 15, 1 << 16, 1 << 17, 1 << 18, 1 << 19}) {
      RegistrationOptions o = base;
      o.maxSamplesPerLevel = s;
      run("samples", o);
    }
    for (int bins : {16, 32, 48, 64}) {
      RegistrationOptions o = base;
      o.bins = bins;
      run("bins", o);
    }
    for (int levels : {1, 2, 3, 4, 5}) {
      RegistrationOptions o = base;
      o.levels = levels;
      run("levels", o);
    }
    out["runs"] = rows;
  } else if (a.mode == "capture") {
    // Random axis and direction per trial; rotation angle and shift grow together up to
    // 25 degrees and 35 mm (the 3DRA-CT capture range that Ruijters et al. 2011 report), or up
    // to 10 degrees / 10 mm for the real co-registered MR pair (--kind stroke: T2 onto T1,
    // truth = identity), the goal for real multimodal pairs.
    const bool stroke = a.kind == "stroke";
    Volume fixedVolume, movingVolume;
    if (stroke) {
      auto t1 = io::readVolume(a.data + "/stroke_T1.nii.gz"), t2 = io::readVolume(a.data + "/stroke_T2.nii.gz");
      if (!t1.ok() || !t2.ok()) {
        std::fprintf(stderr, "%s\n", (!t1.ok() ? t1.error() : t2.error()).message.c_str());
        return 1;
      }
      fixedVolume = std::move(t1).value();
      movingVolume = std::move(t2).value();
    } else {
      fixedVolume = fixed.volume;
      movingVolume = phantom(kind, a.size, Mat4(1.0)).volume;
    }
    const std::vector<Vec3> capturePoints = stroke ? targetPointsInFixed(fixedVolume) : points;
    const double maxAngleDeg = stroke ? 10.0 : 25.0, maxShiftMm = stroke ? 10.0 : 35.0;
    std::mt19937 rng(a.seed);
    std::normal_distribution<double> gauss;
    json rows = json::array();
    for (double fraction : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      const double angle = maxAngleDeg * fraction, shift = maxShiftMm * fraction;
      int success = 0;
      std::vector<double> tres;
      double seconds = 0.0;
      for (int t = 0; t < a.trials; ++t) {
        const Vec3 axis(gauss(rng), gauss(rng), gauss(rng)), dir(gauss(rng), gauss(rng), gauss(rng));
        // The perturbation moves the moving volume's header: moving world' = P * moving world,
        // so the truth becomes P (the phantom itself is at identity).
        const Mat4 p = rigid(axis, angle, dir, shift);
        Volume m = movingVolume;
        m.setWorldFromVoxel(glm::translate(Mat4(1.0), movingVolume.centerWorld()) * p *
                            glm::translate(Mat4(1.0), -movingVolume.centerWorld()) * m.worldFromVoxel());
        const Mat4 t2 = glm::translate(Mat4(1.0), movingVolume.centerWorld()) * p *
                        glm::translate(Mat4(1.0), -movingVolume.centerWorld());
        RegistrationOptions o = base;
        o.samplingSeed = a.seed + uint32_t(t);
        auto r = registerRigid(fixedVolume, m, o, &ctx);
        const double tre = r.ok() ? targetRegistrationError(r->movingFromFixed, t2, capturePoints).meanMm : 1e9;
        if (r.ok()) seconds += r->seconds;
        tres.push_back(tre);
        success += tre < 1.0 ? 1 : 0;
      }
      json row{{"angle_deg", angle}, {"shift_mm", shift}, {"trials", a.trials}, {"success", success},
               {"success_rate", double(success) / a.trials}, {"tre_mean_mm", tres}, {"mean_seconds", seconds / a.trials}};
      std::fprintf(stderr, "%s\n", row.dump().c_str());
      rows.push_back(row);
    }
    out["capture"] = rows;
  } else {
    std::fprintf(stderr, "unknown --mode %s\n", a.mode.c_str());
    return 2;
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

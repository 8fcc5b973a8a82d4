// End-to-end rigid registration on the compute path: phantom pairs with known transforms
// (CT-like and MR-like moving volumes against the 3DRA-like fixed one), the start-up case of
// far-apart world origins, a user initial transform, progress and cancellation. These run the
// metric on the device whatever its type (MetricBackend::Device); the last case checks the
// automatic choice, which on a CPU device (lavapipe) is the fast CPU path.
#include <catch2/catch.hpp>

#include "gpu/gpu_fixture.h"
#include "gpu/registration/registration_fixtures.h"
#include "registration/registration.h"
#include "registration/target_error.h"

using namespace af;
using namespace af::registration;

namespace {
constexpr int kSize = 96;  // 2.1 mm (3DRA) and 2.4 mm (CT/MR) voxels: fast on lavapipe

double meanTre(const RegistrationResult& r, const Mat4& truth, const Volume& fixed) {
  return targetRegistrationError(r.movingFromFixed, truth, targetPointsInFixed(fixed)).meanMm;
}
}  // namespace

TEST_CASE("CT-like and MR-like phantoms are registered to the 3DRA phantom within 0.5 mm", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const Mat4 truth = test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, kSize, Mat4(1.0));
  for (sim::PhantomKind kind : {sim::PhantomKind::Ct, sim::PhantomKind::Mr}) {
    for (MetricKind metric : {MetricKind::MutualInformation, MetricKind::NormalizedMutualInformation}) {
      const sim::Phantom& moving = test::cachedPhantom(kind, kSize, truth);
      RegistrationOptions o;
      o.metricBackend = RegistrationOptions::MetricBackend::Device;  // the kernel, on any device
      o.metric = metric;
      auto r = registerRigid(fixed.volume, moving.volume, o, &test::gpu());
      CAPTURE(sim::phantomKindName(kind), metricKindName(metric));
      REQUIRE(r.ok());
      const double tre = meanTre(*r, truth, fixed.volume);
      CAPTURE(tre, r->evaluations, r->seconds);
      CHECK(tre < 0.5);
      CHECK(r->converged);
      CHECK(r->backend == "gpu");
      CHECK(r->levels.size() >= 2);
      CHECK(r->sharedInformation > 0.1);
    }
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("World origins far apart are recovered by the centre-of-mass pre-alignment", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  // The CT's header puts its grid 400 mm away from the 3DRA's; the head is inside both.
  const Vec3 originMm(250.0, -300.0, 120.0);
  const Mat4 truth = glm::translate(Mat4(1.0), originMm) * test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, kSize, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Ct, kSize, truth, originMm);
  RegistrationOptions o;
  o.metricBackend = RegistrationOptions::MetricBackend::Device;  // the kernel, on any device
  auto r = registerRigid(fixed.volume, moving.volume, o, &test::gpu());
  REQUIRE(r.ok());
  CHECK(r->preAlignmentUsed == "centre_of_mass");
  CHECK(meanTre(*r, truth, fixed.volume) < 0.5);
  CHECK(r->converged);

  o.preAlignment = PreAlignment::None;
  auto refused = registerRigid(fixed.volume, moving.volume, o, &test::gpu());
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().code == ErrorCode::InvalidArgument);
  CHECK(refused.error().message.find("do not overlap") != std::string::npos);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("A rough initial transform is refined without pre-alignment", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const Mat4 truth = test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, kSize, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Mr, kSize, truth);
  RegistrationOptions o;
  o.metricBackend = RegistrationOptions::MetricBackend::Device;  // the kernel, on any device
  o.preAlignment = PreAlignment::None;
  o.initialMovingFromFixed = truth * test::knownRigid(-4.0, 6.0);  // a rough manual alignment
  auto r = registerRigid(fixed.volume, moving.volume, o, &test::gpu());
  REQUIRE(r.ok());
  CHECK(r->preAlignmentUsed == "initial");
  CHECK(meanTre(*r, truth, fixed.volume) < 0.5);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("Progress is reported per evaluation and per level, and cancellation stops the run", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const Mat4 truth = test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, kSize, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Ct, kSize, truth);
  RegistrationOptions o;
  o.metricBackend = RegistrationOptions::MetricBackend::Device;  // the kernel, on any device
  o.levels = 2;
  int calls = 0, levelsDone = 0, lastEvaluations = 0;
  bool monotonic = true;
  auto r = registerRigid(fixed.volume, moving.volume, o, &test::gpu(), [&](const RegistrationProgress& p) {
    ++calls;
    levelsDone += p.levelFinished ? 1 : 0;
    monotonic = monotonic && p.evaluations >= lastEvaluations;
    lastEvaluations = p.evaluations;
    return true;
  });
  REQUIRE(r.ok());
  CHECK(levelsDone == 2);
  CHECK(calls > 50);
  CHECK(monotonic);

  int seen = 0;
  auto cancelled = registerRigid(fixed.volume, moving.volume, o, &test::gpu(),
                                 [&](const RegistrationProgress&) { return ++seen < 20; });
  REQUIRE_FALSE(cancelled.ok());
  CHECK(cancelled.error().code == ErrorCode::Cancelled);
  CHECK(seen == 20);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("A moving volume that does not show the anatomy is refused, not reported as registered",
          "[gpu][registration]") {
  AF_REQUIRE_GPU();
  // The CT grid is centred 900 mm from the head: it images only air and noise.
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, 64, Mat4(1.0));
  const sim::Phantom& empty = test::cachedPhantom(sim::PhantomKind::Ct, 64, Mat4(1.0), Vec3(900.0, 0.0, 0.0));
  RegistrationOptions o;
  o.metricBackend = RegistrationOptions::MetricBackend::Device;  // the kernel, on any device
  o.levels = 1;
  o.maxEvaluationsPerLevel = 200;  // the metric is flat there; the budget only bounds the run time
  auto r = registerRigid(fixed.volume, empty.volume, o, &test::gpu());
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::NotConverged);
  CHECK(r.error().message.find("no information") != std::string::npos);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

// The symmetric metric on the compute path (two evaluators per level, the second on the moving
// grid under T^-1) and the quadratic polish: a volume registered with itself comes back to the
// identity to 1e-3 mm, as on the CPU (tests/unit/stress/test_stress_registration.cpp). Measured
// 4-6e-6 mm from three starts; symmetric without the polish 0.0006-0.0013 mm.
TEST_CASE("The symmetric, polished metric registers a volume with itself to the identity on the GPU",
          "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const sim::Phantom& volume = test::cachedPhantom(sim::PhantomKind::Ct, 64, Mat4(1.0));
  const Vec3 c = volume.volume.centerWorld();
  RegistrationOptions o;
  o.metricBackend = RegistrationOptions::MetricBackend::Device;  // the kernel, on any device
  o.symmetric = true;
  o.polish = true;
  o.preAlignment = PreAlignment::None;
  o.initialMovingFromFixed = glm::translate(Mat4(1.0), c) * test::knownRigid(3.0, 3.0) * glm::translate(Mat4(1.0), -c);
  o.toleranceMm = 1e-4;
  o.relativeTolerance = 1e-9;
  o.maxIterationsPerLevel = 30;
  o.bins = 32;
  auto r = registerRigid(volume.volume, volume.volume, o, &test::gpu());
  REQUIRE(r.ok());
  CHECK(r->backend == "gpu");
  CHECK(r->levels.back().polish.rfind("applied", 0) == 0);
  const TargetError e = targetRegistrationError(r->movingFromFixed, Mat4(1.0), targetPointsInFixed(volume.volume, 5));
  CAPTURE(r->evaluations, r->seconds, e.meanMm, r->levels.back().polish);
  CHECK(e.maxMm < 1e-3);
  WARN("GPU symmetric polished self-registration 64^3: max error " << e.maxMm << " mm, " << r->evaluations
                                                                  << " evaluations, " << r->seconds << " s");
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("On a CPU Vulkan device the automatic backend runs the metric on the CPU path, with the device's result",
          "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const Mat4 truth = test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, kSize, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Ct, kSize, truth);
  RegistrationOptions automatic;
  RegistrationOptions device = automatic;
  device.metricBackend = RegistrationOptions::MetricBackend::Device;
  auto a = registerRigid(fixed.volume, moving.volume, automatic, &test::gpu());
  auto d = registerRigid(fixed.volume, moving.volume, device, &test::gpu());
  REQUIRE(a.ok());
  REQUIRE(d.ok());
  const bool cpuDevice = test::gpu().isCpuDevice();
  CAPTURE(test::gpu().deviceName(), a->seconds, d->seconds);
  CHECK(a->backend == (cpuDevice ? "cpu" : "gpu"));
  CHECK(d->backend == "gpu");
  for (const LevelReport& l : a->levels) {
    CAPTURE(l.level, l.samples);
    if (cpuDevice) CHECK(l.backend == "cpu-fast");
    else CHECK(l.backend == (l.samples >= 65536 ? "gpu" : "cpu-fast"));
  }
  // The two paths bin the same samples within float rounding: the same optimum to well under
  // the 0.5 mm that both must reach.
  const double treA = meanTre(*a, truth, fixed.volume), treD = meanTre(*d, truth, fixed.volume);
  const double apart = targetRegistrationError(a->movingFromFixed, d->movingFromFixed, targetPointsInFixed(fixed.volume)).meanMm;
  CAPTURE(treA, treD, apart);
  CHECK(treA < 0.5);
  CHECK(treD < 0.5);
  CHECK(apart < 0.05);
  CHECK(a->verdict.confirmed);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

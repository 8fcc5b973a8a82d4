// The compute-shader joint histogram and metric against the double-precision CPU reference,
// run-to-run determinism, and the failures that must be typed errors, never numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "gpu/gpu_fixture.h"
#include "gpu/registration/registration_fixtures.h"
#include "registration/cpu_metric.h"
#include "registration/gpu_metric.h"
#include "support/sampling_mask.h"

using namespace af;
using namespace af::registration;

namespace {

HistogramSpec specFor(const Volume& fixed, const Volume& moving, int bins) {
  HistogramSpec s;
  s.bins = bins;
  s.fixedRange = fixed.valueRange();
  s.movingRange = moving.valueRange();
  return s;
}

std::shared_ptr<const MetricLevel> level(const Volume& fixed, const Volume& moving, int bins, int64_t maxSamples) {
  auto l = makeMetricLevel(fixed, moving, specFor(fixed, moving, bins), maxSamples, 7);
  if (!l.ok()) FAIL(l.error().message);
  return *l;
}

std::unique_ptr<GpuMetricEvaluator> gpuEvaluator(std::shared_ptr<const MetricLevel> l) {
  auto e = GpuMetricEvaluator::create(test::gpu(), std::move(l));
  if (!e.ok()) FAIL(e.error().message);
  return std::move(e).value();
}

// Sum of |a - b| over cells, in samples.
double histogramDistanceSamples(const JointHistogram& a, const JointHistogram& b) {
  double d = 0.0;
  for (size_t c = 0; c < a.counts.size(); ++c) d += std::abs(double(a.counts[c]) - double(b.counts[c]));
  return d / double(a.weightOne);
}

// The device histogram against the reference's: the same samples, at most two flipped at the
// moving grid's faces, whole sample weights, and cells within a small fraction of a sample
// summed over all samples (the argument below).
void checkHistogramsAgree(const JointHistogram& gpu, const JointHistogram& reference) {
  CHECK(gpu.samples == reference.samples);
  CHECK(std::abs(gpu.outside - reference.outside) <= 2);
  CHECK(gpu.totalWeight() == uint64_t(gpu.inside()) * gpu.weightOne);
  const double distance = histogramDistanceSamples(gpu, reference);
  CAPTURE(distance, reference.inside(), reference.outside);
  CHECK(distance <= 1e-3 * double(reference.inside()) + 4.0);
}

}  // namespace

// Why 1e-5 holds: the fixed bins are shared (exact), and the moving intensity is binned with
// linear weights, so the float texture position (error ~1e-5 voxel) and float filtering change
// each sample's weights by ~1e-5 * |gradient in bins/voxel| + one rounding unit of 1/weightOne,
// moving ~1e-4 of a sample's weight at most; no sample jumps a bin. The histograms therefore
// differ by a small fraction of a sample summed over all samples, and the metric by far less
// than 1e-5 relative. Only the inside/outside test is discrete; it flips only for a sample
// within ~1e-5 voxel of the moving grid's face, so at most a couple of samples, checked below.
TEST_CASE("GPU mutual information equals the double CPU reference to 1e-5 relative", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const Mat4 truth = test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, 64, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Ct, 64, truth);
  const Mat4 transforms[] = {truth, Mat4(1.0), truth * test::knownRigid(3.0, 4.0)};
  for (int64_t maxSamples : {int64_t(0), int64_t(30000)}) {
    for (int bins : {32, 64}) {
      auto l = level(fixed.volume, moving.volume, bins, maxSamples);
      CpuMetricEvaluator cpu(l);
      auto gpu = gpuEvaluator(l);
      for (const Mat4& t : transforms) {
        CAPTURE(maxSamples, bins, l->lattice.strideVoxels);
        auto hc = cpu.histogram(t);
        auto hg = gpu->histogram(t);
        REQUIRE(hc.ok());
        REQUIRE(hg.ok());
        checkHistogramsAgree(*hg, *hc);
        for (MetricKind kind : {MetricKind::MutualInformation, MetricKind::NormalizedMutualInformation}) {
          auto vc = metricFromHistogram(*hc, kind, 0.1);
          auto vg = metricFromHistogram(*hg, kind, 0.1);
          REQUIRE(vc.ok());
          REQUIRE(vg.ok());
          CAPTURE(metricKindName(kind), vc->value, vg->value);
          CHECK(std::abs(vg->value - vc->value) <= 1e-5 * std::abs(vc->value));
        }
      }
    }
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

// A masked level walks only its listed points (MetricLevel::sampledPoints): the same bound
// against the reference, with a mask that leaves most of the lattice out and samples outside
// the moving grid at the shifted pose.
TEST_CASE("GPU histograms of a masked level equal the double CPU reference", "[gpu][registration][mask]") {
  AF_REQUIRE_GPU();
  const Mat4 truth = test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, 64, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Ct, 64, truth);
  const Volume mask = test::ballMask(fixed.volume, Vec3(40.0, 28.0, 32.0), 12.0, 101);
  for (int64_t maxSamples : {int64_t(0), int64_t(3000)}) {
    auto made = makeMetricLevel(fixed.volume, moving.volume, specFor(fixed.volume, moving.volume, 64), maxSamples, 7, &mask);
    REQUIRE(made.ok());
    auto l = *made;
    CAPTURE(maxSamples, l->lattice.strideVoxels, l->sampleCount, l->lattice.count());
    CHECK(l->sampleCount < l->lattice.count() / 4);
    CpuMetricEvaluator cpu(l);
    auto gpu = gpuEvaluator(l);
    for (const Mat4& t : {truth, Mat4(1.0), glm::translate(truth, Vec3(60.0, 0.0, 0.0))}) {
      auto hc = cpu.histogram(t);
      auto hg = gpu->histogram(t);
      REQUIRE(hc.ok());
      REQUIRE(hg.ok());
      checkHistogramsAgree(*hg, *hc);
      auto vc = metricOverAllSamples(*hc, l->fixedBinTotals, MetricKind::MutualInformation, 0.1);
      auto vg = metricOverAllSamples(*hg, l->fixedBinTotals, MetricKind::MutualInformation, 0.1);
      REQUIRE(vc.ok());
      REQUIRE(vg.ok());
      CHECK(std::abs(vg->value - vc->value) <= 1e-5 * std::abs(vc->value) + 1e-9);
    }
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("GPU joint histograms are bit-identical over 10 runs", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const Mat4 truth = test::knownRigid(8.0, 10.0);
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, 64, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Mr, 64, truth);
  auto gpu = gpuEvaluator(level(fixed.volume, moving.volume, 64, 0));
  auto first = gpu->histogram(truth);
  REQUIRE(first.ok());
  for (int run = 1; run < 10; ++run) {
    auto again = gpu->histogram(truth);
    REQUIRE(again.ok());
    CHECK(again->outside == first->outside);
    CHECK(again->counts == first->counts);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("No overlap is a typed error on both paths, never a number", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, 64, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Ct, 64, Mat4(1.0));
  auto l = level(fixed.volume, moving.volume, 64, 0);
  CpuMetricEvaluator cpu(l);
  auto gpu = gpuEvaluator(l);
  const Mat4 farAway = glm::translate(Mat4(1.0), Vec3(500.0, 0.0, 0.0));
  // 90% of the fixed lattice outside: below the 10% overlap threshold.
  const Mat4 sliver = glm::translate(Mat4(1.0), Vec3(0.0, 0.0, 200.0));
  for (const Mat4& t : {farAway, sliver}) {
    for (MetricEvaluator* e : {static_cast<MetricEvaluator*>(&cpu), static_cast<MetricEvaluator*>(gpu.get())}) {
      auto v = e->evaluate(t, MetricKind::MutualInformation);
      REQUIRE_FALSE(v.ok());
      CHECK(v.error().code == ErrorCode::NumericalFailure);
      CHECK(v.error().message.find("overlap") != std::string::npos);
    }
  }
  auto nanTransform = gpu->evaluate(Mat4(std::numeric_limits<double>::quiet_NaN()), MetricKind::MutualInformation);
  REQUIRE_FALSE(nanTransform.ok());
  CHECK(nanTransform.error().code == ErrorCode::NumericalFailure);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("Constant and NaN volumes are rejected with a typed error", "[gpu][registration]") {
  AF_REQUIRE_GPU();
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, 64, Mat4(1.0));
  auto constant = Volume::create({32, 32, 32}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel(Vec3(3.0), Vec3(-48.0)));
  REQUIRE(constant.ok());
  for (int64_t i = 0; i < constant->voxelCount(); ++i) constant->setStored(i, 500.0);
  auto l1 = makeMetricLevel(fixed.volume, *constant, specFor(fixed.volume, *constant, 64), 0, 1);
  REQUIRE_FALSE(l1.ok());
  CHECK(l1.error().code == ErrorCode::NumericalFailure);
  CHECK(l1.error().message.find("constant") != std::string::npos);

  auto withNan = Volume::create({32, 32, 32}, VoxelType::Float32, Volume::axisAlignedWorldFromVoxel(Vec3(3.0), Vec3(-48.0)));
  REQUIRE(withNan.ok());
  for (int64_t i = 0; i < withNan->voxelCount(); ++i) withNan->data<float>()[i] = float(i % 97);
  withNan->data<float>()[1234] = std::numeric_limits<float>::quiet_NaN();
  auto l2 = makeMetricLevel(fixed.volume, *withNan, specFor(fixed.volume, *withNan, 64), 0, 1);
  REQUIRE_FALSE(l2.ok());
  CHECK(l2.error().code == ErrorCode::NumericalFailure);
  // The texture upload refuses NaN voxels too, so no path can turn them into a metric.
  auto tex = vk::uploadVolume(test::gpu(), *withNan);
  REQUIRE_FALSE(tex.ok());
  CHECK(tex.error().code == ErrorCode::NumericalFailure);
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("the joint histogram's groups keep an invocation under the device's loop limit", "[registration][gpu][limit]") {
  // 64 bins (what 32 KiB of shared memory holds). llvmpipe ends an invocation's loops after
  // 65535 iterations in all; 48 groups over 200 M samples would need about 74000 a group.
  const size_t cells = 64 * 64;
  const int64_t many = 200'000'000;
  CHECK(registration::histogramLoopIterations((many + 47) / 48, cells) > 65535);
  const auto unlimited = registration::histogramGroupSizing(many, cells, 0);
  CHECK(unlimited.groups == 48);
  const auto limited = registration::histogramGroupSizing(many, cells, 65535);
  INFO(limited.groups << " groups of " << limited.samplesPerGroup << " samples");
  CHECK(limited.groups > 48);
  CHECK(int64_t(limited.groups) * limited.samplesPerGroup >= many);
  CHECK(int64_t(limited.groups - 1) * limited.samplesPerGroup < many);
  CHECK(registration::histogramLoopIterations(limited.samplesPerGroup, cells) <= 65535 / 2);
  // Today's levels (avm_angio's full lattice, 16.6 M samples) keep their 48 groups.
  const auto avm = registration::histogramGroupSizing(16'595'482, cells, 65535);
  CHECK(avm.groups == 48);
  CHECK(registration::histogramLoopIterations(avm.samplesPerGroup, cells) <= 65535 / 2);
  // A small level on the device this binary runs on: the usual few dozen groups.
  const auto small = registration::histogramGroupSizing(100'000, cells, test::gpu().shaderLoopLimit());
  CHECK(small.groups == 12);
}

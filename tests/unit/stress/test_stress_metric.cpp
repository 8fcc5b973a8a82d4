// Mutual information on the histograms that break naive code: all mass in one bin, no overlap,
// intensity ranges of 1e30, volumes placed 1e5 mm from the origin. Every evaluation must be a
// typed error or a finite number, never NaN.
#include <catch2/catch.hpp>

#include <cmath>

#include "registration/cpu_metric.h"
#include "registration/joint_histogram.h"
#include "registration/sample_lattice.h"

using namespace af;
using namespace af::registration;

namespace {

Volume ramp(const Dims3& d, double scale, const Vec3& origin) {
  Volume v = Volume::create(d, VoxelType::Float32, Volume::axisAlignedWorldFromVoxel(Vec3(1.0), origin)).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.data<float>()[i] = float(double((i * 7) % 23) * scale);
  return v;
}

HistogramSpec specFor(const Volume& f, const Volume& m, int bins = 32) {
  HistogramSpec s;
  s.bins = bins;
  s.fixedRange = f.valueRange();
  s.movingRange = m.valueRange();
  s.weightOne = 16;
  return s;
}

void checkFiniteOrTyped(const Result<MetricValue>& r) {
  if (r.ok()) {
    CHECK(std::isfinite(r->value));
    CHECK(std::isfinite(r->overlapFraction));
  } else {
    CHECK(r.error().code == ErrorCode::NumericalFailure);
    CHECK_FALSE(r.error().message.empty());
  }
}

}  // namespace

TEST_CASE("MI of a one-bin histogram is 0 or a typed error, never NaN", "[stress][metric]") {
  for (MetricKind kind : {MetricKind::MutualInformation, MetricKind::NormalizedMutualInformation}) {
    JointHistogram h;
    h.bins = 8;
    h.weightOne = 4;
    h.samples = 1000;
    h.counts.assign(64, 0);
    h.counts[9] = 4000;  // every sample in one cell
    auto r = metricFromHistogram(h, kind, 0.1);
    checkFiniteOrTyped(r);
    if (r.ok() && kind == MetricKind::MutualInformation) CHECK(r->value == Approx(0.0).margin(1e-12));
    const Entropies e = entropiesOf(h);
    CHECK(std::isfinite(e.fixed));
    CHECK(std::isfinite(e.joint));
  }
}

TEST_CASE("MI with empty overlap or an empty histogram is a NumericalFailure", "[stress][metric]") {
  JointHistogram empty;
  empty.bins = 8;
  empty.counts.assign(64, 0);
  for (int64_t samples : {int64_t(0), int64_t(100)}) {
    empty.samples = samples;
    empty.outside = samples;
    auto r = metricFromHistogram(empty, MetricKind::MutualInformation, 0.1);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::NumericalFailure);
  }
  // Through the CPU evaluator: the moving volume moved 1 km away overlaps nothing.
  const Volume f = ramp({12, 12, 12}, 1.0, Vec3(0.0));
  const Volume m = ramp({12, 12, 12}, 1.0, Vec3(0.0));
  auto level = makeMetricLevel(f, m, specFor(f, m), 4096, 1);
  REQUIRE(level.ok());
  CpuMetricEvaluator cpu(level.value(), 2);
  auto far = cpu.evaluate(glm::translate(Mat4(1.0), Vec3(1e6, 0, 0)), MetricKind::MutualInformation);
  REQUIRE_FALSE(far.ok());
  CHECK(far.error().code == ErrorCode::NumericalFailure);
  checkFiniteOrTyped(cpu.evaluate(Mat4(1.0), MetricKind::NormalizedMutualInformation));
}

TEST_CASE("MI with huge intensity ranges and far origins stays finite", "[stress][metric]") {
  for (double scale : {1e-30, 1e-6, 1.0, 1e6, 1e30})
    for (double origin : {0.0, 1e5, -1e5}) {
      INFO("scale " << scale << " origin " << origin);
      const Volume f = ramp({12, 10, 8}, scale, Vec3(origin));
      const Volume m = ramp({12, 10, 8}, scale, Vec3(origin));
      auto level = makeMetricLevel(f, m, specFor(f, m), 4096, 3);
      if (!level.ok()) {
        CHECK(level.error().code == ErrorCode::NumericalFailure);
        continue;
      }
      CpuMetricEvaluator cpu(level.value(), 2);
      for (const Mat4& t : {Mat4(1.0), glm::translate(Mat4(1.0), Vec3(0.5, -0.25, 0.125)),
                            rigidFromRotationVector(Vec3(0.0, 0.0, 0.2), Vec3(0.0))}) {
        auto mi = cpu.evaluate(t, MetricKind::MutualInformation);
        checkFiniteOrTyped(mi);
        auto nmi = cpu.evaluate(t, MetricKind::NormalizedMutualInformation);
        checkFiniteOrTyped(nmi);
        if (nmi.ok()) CHECK((nmi->value >= 1.0 - 1e-9 && nmi->value <= 2.0 + 1e-9));
      }
      // Self-similarity at identity is the maximum: the far origin must not cost precision.
      auto self = cpu.evaluate(Mat4(1.0), MetricKind::MutualInformation);
      auto shifted = cpu.evaluate(glm::translate(Mat4(1.0), Vec3(0.5, 0, 0)), MetricKind::MutualInformation);
      if (self.ok() && shifted.ok()) CHECK(self->value > shifted->value);
    }
}

TEST_CASE("A constant volume or a non-finite range is refused up front", "[stress][metric]") {
  HistogramSpec s;
  s.bins = 16;
  s.fixedRange = {5.0, 5.0};
  s.movingRange = {0.0, 1.0};
  auto c = validateHistogramSpec(s);
  REQUIRE_FALSE(c.ok());
  CHECK(c.error().code == ErrorCode::NumericalFailure);
  s.fixedRange = {0.0, HUGE_VAL};
  CHECK_FALSE(validateHistogramSpec(s).ok());
  s.fixedRange = {-HUGE_VAL, 0.0};
  CHECK_FALSE(validateHistogramSpec(s).ok());
  s.fixedRange = {0.0, std::nan("")};
  CHECK_FALSE(validateHistogramSpec(s).ok());
}

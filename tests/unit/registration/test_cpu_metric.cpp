// The CPU metric paths: the double reference against the fast float path, determinism over
// thread counts, the lattice rule, and the metric's behaviour around the alignment.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "registration/cpu_metric.h"
#include "registration/fast_cpu_metric.h"
#include "sim/phantom.h"
#include "support/sampling_mask.h"

using namespace af;
using namespace af::registration;

namespace {
const sim::Phantom& phantom(sim::PhantomKind kind, const Mat4& movingFromFixed = Mat4(1.0)) {
  static std::map<int, sim::Phantom> cache;
  const int key = int(kind) * 2 + (movingFromFixed == Mat4(1.0) ? 0 : 1);
  auto it = cache.find(key);
  if (it == cache.end()) {
    sim::PhantomOptions o;
    o.kind = kind;
    o.size = 48;
    o.movingFromFixed = movingFromFixed;
    it = cache.emplace(key, sim::generatePhantom(o).value()).first;
  }
  return it->second;
}

std::shared_ptr<const MetricLevel> level(const Volume& fixed, const Volume& moving, int64_t maxSamples) {
  HistogramSpec s;
  s.fixedRange = fixed.valueRange();
  s.movingRange = moving.valueRange();
  auto l = makeMetricLevel(fixed, moving, s, maxSamples, 3);
  if (!l.ok()) FAIL(l.error().message);
  return *l;
}

const Mat4 kTruth = rigidFromRotationVector(Vec3(0.05, -0.08, 0.1), Vec3(4.0, -6.0, 3.0));
}  // namespace

TEST_CASE("The fast float CPU path equals the double reference to 1e-5 relative", "[registration]") {
  auto l = level(phantom(sim::PhantomKind::Angio).volume, phantom(sim::PhantomKind::Ct, kTruth).volume, 0);
  CpuMetricEvaluator reference(l);
  FastCpuMetricEvaluator fast(l);
  for (const Mat4& t : {kTruth, Mat4(1.0)}) {
    for (MetricKind kind : {MetricKind::MutualInformation, MetricKind::NormalizedMutualInformation}) {
      auto a = reference.evaluate(t, kind), b = fast.evaluate(t, kind);
      REQUIRE(a.ok());
      REQUIRE(b.ok());
      CHECK(std::abs(a->value - b->value) <= 1e-5 * a->value);
    }
  }
}

TEST_CASE("CPU histograms do not depend on the thread count", "[registration]") {
  auto l = level(phantom(sim::PhantomKind::Angio).volume, phantom(sim::PhantomKind::Mr, kTruth).volume, 20000);
  CpuMetricEvaluator one(l, 1), three(l, 3);
  auto a = one.histogram(kTruth), b = three.histogram(kTruth);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->counts == b->counts);
  CHECK(a->outside == b->outside);
  CHECK(a->totalWeight() == uint64_t(a->inside()) * a->weightOne);
}

TEST_CASE("Lattices respect the sample budget and stay on the fixed grid", "[registration]") {
  const Dims3 d{100, 90, 80};
  const SampleLattice full = makeSampleLattice(d, 0, 1);
  CHECK(full.strideVoxels == 1);
  CHECK(full.count() == d.count());
  const SampleLattice sparse = makeSampleLattice(d, 50000, 9);
  CHECK(sparse.count() <= 50000);
  CHECK(sparse.strideVoxels == 3);
  bool inGrid = true, jittered = false;
  for (int64_t k = 0; k < sparse.dims.z; ++k)
    for (int64_t j = 0; j < sparse.dims.y; ++j)
      for (int64_t i = 0; i < sparse.dims.x; ++i) {
        const auto v = sparse.fixedVoxel(i, j, k);
        inGrid = inGrid && v[0] < d.x && v[1] < d.y && v[2] < d.z && v[0] >= i * 3 && v[2] >= k * 3;
        jittered = jittered || v[0] != i * 3;
      }
  CHECK(inGrid);
  CHECK(jittered);
}

TEST_CASE("MI peaks at the true transform and counts samples outside the moving grid", "[registration]") {
  const Volume& fixed = phantom(sim::PhantomKind::Angio).volume;
  auto l = level(fixed, phantom(sim::PhantomKind::Ct, kTruth).volume, 0);
  FastCpuMetricEvaluator e(l);
  const double atTruth = e.evaluate(kTruth, MetricKind::MutualInformation)->value;
  for (const Vec3& shift : {Vec3(3, 0, 0), Vec3(0, -3, 0), Vec3(0, 0, 3)})
    CHECK(e.evaluate(glm::translate(Mat4(1.0), shift) * kTruth, MetricKind::MutualInformation)->value < atTruth);
  // Half the fixed field of view pushed out of the moving grid along x.
  Vec3 lo, hi;
  fixed.worldBounds(lo, hi);
  auto h = e.histogram(glm::translate(Mat4(1.0), Vec3(0.6 * (hi.x - lo.x), 0, 0)) * kTruth);
  REQUIRE(h.ok());
  CHECK(h->overlapFraction() > 0.2);
  CHECK(h->overlapFraction() < 0.7);
}

TEST_CASE("On a masked level the fast path walks only the listed points and equals the double reference",
          "[registration][mask]") {
  const Volume& fixed = phantom(sim::PhantomKind::Angio).volume;
  const Volume& moving = phantom(sim::PhantomKind::Ct, kTruth).volume;
  const Volume mask = test::ballMask(fixed, Vec3(30.0, 20.0, 24.0), 9.0, 97);
  for (int64_t maxSamples : {int64_t(0), int64_t(1500)}) {
    HistogramSpec spec;
    spec.fixedRange = fixed.valueRange();
    spec.movingRange = moving.valueRange();
    auto made = makeMetricLevel(fixed, moving, spec, maxSamples, 3, &mask);
    REQUIRE(made.ok());
    const MetricLevel& L = **made;
    CAPTURE(maxSamples, L.lattice.strideVoxels, L.sampleCount, L.lattice.count());
    // The list holds exactly the sampled lattice points, ascending, and they are a minority here.
    REQUIRE(int64_t(L.sampledPoints.size()) == L.sampleCount);
    CHECK(L.sampleCount < L.lattice.count() / 4);
    for (size_t n = 0; n < L.sampledPoints.size(); ++n) {
      CHECK(L.fixedBins[L.sampledPoints[n]] != kMaskedOutBin);
      if (n > 0) CHECK(L.sampledPoints[n] > L.sampledPoints[n - 1]);
    }
    CpuMetricEvaluator reference(*made);
    FastCpuMetricEvaluator fast(*made, 1), fastThree(*made, 3);
    for (const Mat4& t : {kTruth, Mat4(1.0), glm::translate(kTruth, Vec3(25.0, 0.0, 0.0))}) {
      auto a = reference.histogram(t), b = fast.histogram(t), c = fastThree.histogram(t);
      REQUIRE(a.ok());
      REQUIRE(b.ok());
      REQUIRE(c.ok());
      CHECK(b->counts == c->counts);
      CHECK(b->outside == c->outside);
      CHECK(std::abs(a->outside - b->outside) <= 1);
      CHECK(b->totalWeight() == uint64_t(b->inside()) * b->weightOne);
      double distance = 0.0;
      for (size_t cell = 0; cell < a->counts.size(); ++cell)
        distance += std::abs(double(a->counts[cell]) - double(b->counts[cell]));
      distance /= double(a->weightOne);
      CAPTURE(distance, a->inside(), a->outside);
      CHECK(distance <= 1e-3 * double(a->inside()) + 2.0);
      auto va = metricOverAllSamples(*a, L.fixedBinTotals, MetricKind::MutualInformation, 0.1);
      auto vb = metricOverAllSamples(*b, L.fixedBinTotals, MetricKind::MutualInformation, 0.1);
      REQUIRE(va.ok());
      REQUIRE(vb.ok());
      CHECK(std::abs(va->value - vb->value) <= 1e-5 * std::abs(va->value) + 1e-9);
    }
  }
}

#include "sim_test_helpers.h"

using namespace af;
using namespace af::sim;
using af::sim::test::makePhantom;

namespace {

PhantomOptions noisy(PhantomKind kind, uint64_t seed, int threads) {
  PhantomOptions o;
  o.kind = kind;
  o.size = 40;
  o.seed = seed;
  o.threads = threads;
  o.biasFieldFraction = kind == PhantomKind::Mr ? 0.1 : 0.0;
  o.movingFromFixed = rigidFromRotationVector(Vec3(0.05, 0.1, -0.08), Vec3(3.0, -4.0, 2.5));
  return o;
}

}  // namespace

TEST_CASE("the same options give bit-identical phantoms", "[sim][determinism]") {
  for (PhantomKind kind : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr}) {
    INFO(phantomKindName(kind));
    const Phantom a = makePhantom(noisy(kind, 42, 2));
    const Phantom b = makePhantom(noisy(kind, 42, 2));
    CHECK(a.volume.bytes() == b.volume.bytes());
    CHECK(a.vesselMask.bytes() == b.vesselMask.bytes());
    CHECK(a.volume.worldFromVoxel() == b.volume.worldFromVoxel());
  }
}

TEST_CASE("the thread count does not change a single voxel", "[sim][determinism]") {
  for (PhantomKind kind : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr}) {
    INFO(phantomKindName(kind));
    const Phantom one = makePhantom(noisy(kind, 9, 1));
    CHECK(one.threadsUsed == 1);
    for (int threads : {2, 3, 7}) {
      const Phantom many = makePhantom(noisy(kind, 9, threads));
      CHECK(many.threadsUsed == threads);
      CHECK(many.volume.bytes() == one.volume.bytes());
      CHECK(many.vesselMask.bytes() == one.vesselMask.bytes());
    }
  }
}

TEST_CASE("a different seed changes the noise and nothing else", "[sim][determinism]") {
  for (PhantomKind kind : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr}) {
    INFO(phantomKindName(kind));
    const Phantom a = makePhantom(noisy(kind, 1, 2));
    const Phantom b = makePhantom(noisy(kind, 2, 2));
    CHECK(a.volume.bytes() != b.volume.bytes());
    CHECK(a.vesselMask.bytes() == b.vesselMask.bytes());
    PhantomOptions cleanA = noisy(kind, 1, 2), cleanB = noisy(kind, 2, 2);
    cleanA.withNoise = cleanB.withNoise = false;
    CHECK(makePhantom(cleanA).volume.bytes() == makePhantom(cleanB).volume.bytes());
  }
}

TEST_CASE("the anatomy seed changes the vessel tree but not the head", "[sim][determinism]") {
  PhantomOptions o = af::sim::test::cleanOptions(PhantomKind::Angio, 40);
  const Phantom a = makePhantom(o);
  o.anatomySeed = 2;
  const Phantom b = makePhantom(o);
  CHECK(a.vesselMask.bytes() != b.vesselMask.bytes());
  CHECK(a.anatomy.vessels.segments.size() != 0);
  CHECK(a.anatomy.head.tumour.centerMm == b.anatomy.head.tumour.centerMm);
}

TEST_CASE("noise has the requested sigma in a uniform region", "[sim][noise]") {
  // Two seeds over the same anatomy differ by noise only: their difference has sigma * sqrt(2)
  // everywhere, with no need to find a uniform region.
  PhantomOptions o = noisy(PhantomKind::Ct, 3, 2);
  o.noiseSigma = 20.0;
  const Phantom a = makePhantom(o);
  o.seed = 4;
  const Phantom b = makePhantom(o);
  double sum2 = 0.0;
  const int64_t n = a.volume.voxelCount();
  for (int64_t i = 0; i < n; ++i) {
    const double d = a.volume.storedAt(i) - b.volume.storedAt(i);
    sum2 += d * d;
  }
  // Stored int16 (HU + 1024) never clamps here: air is stored as 24 +- noise.
  CHECK(std::sqrt(sum2 / double(n) / 2.0) == Approx(20.0).epsilon(0.02));
  CHECK(a.noiseSigma == 20.0);
}

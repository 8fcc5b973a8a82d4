// Registration of a volume with itself from random starts must come back to the identity: the
// optimiser, pyramid and metric may not drift on perfectly matching data. Also at an origin of
// 1e5 mm, where float coordinates would lose ~0.01 mm (the CPU path works in double).
// Kept small (24^3 phantom: 9.6 mm voxels, the coarsest and hardest case) so that it runs in
// seconds on two cores. The GPU path's counterpart is in tests/gpu/registration.
#include <catch2/catch.hpp>

#include <random>

#include "registration/registration.h"
#include "registration/target_error.h"
#include "sim/phantom.h"

using namespace af;
using namespace af::registration;

namespace {

// The phantom generator keeps its grid near the origin, so the far volume is the same phantom
// with its worldFromVoxel translated.
Volume phantomVolume(const Vec3& originMm, int size) {
  sim::PhantomOptions o;
  o.kind = sim::PhantomKind::Ct;
  o.size = size;
  o.threads = 2;
  auto p = sim::generatePhantom(o);
  REQUIRE(p.ok());
  Volume v = std::move(p).value().volume;
  v.setWorldFromVoxel(glm::translate(Mat4(1.0), originMm) * v.worldFromVoxel());
  return v;
}


struct SelfRegistrationCase {
  Vec3 originMm{0.0};
  int size = 24;
  int starts = 3;
  uint32_t seed = 7;
  double toleranceMm = 0.0;  // < 0: a fraction -toleranceMm of the voxel size
  bool symmetric = false;
  bool polish = false;
};

void selfRegistration(const SelfRegistrationCase& c) {
  const Volume v = phantomVolume(c.originMm, c.size);
  const double tol = c.toleranceMm > 0 ? c.toleranceMm : -c.toleranceMm * v.spacingMm().x;
  std::mt19937 rng(c.seed);
  std::uniform_real_distribution<double> angle(-4.0, 4.0), shift(-4.0, 4.0), axis(-1.0, 1.0);
  const auto points = targetPointsInFixed(v, 5);
  for (int s = 0; s < c.starts; ++s) {
    const Vec3 a = glm::normalize(Vec3(axis(rng), axis(rng), axis(rng)) + Vec3(1e-3));
    const Mat4 start = rigidFromRotationVector(a * degToRad(angle(rng)), Vec3(shift(rng), shift(rng), shift(rng)));
    // Start about the volume centre (a 1e5 mm origin would otherwise turn 4 degrees into metres).
    const Vec3 centre = v.centerWorld();
    RegistrationOptions o;
    o.initialMovingFromFixed = glm::translate(Mat4(1.0), centre) * start * glm::translate(Mat4(1.0), -centre);
    o.preAlignment = PreAlignment::None;
    o.maxSamplesPerLevel = 1 << 14;
    o.toleranceMm = 1e-4;
    o.relativeTolerance = 1e-9;
    o.maxIterationsPerLevel = 30;
    o.cpuThreads = 2;
    o.bins = 32;
    o.symmetric = c.symmetric;
    o.polish = c.polish;
    auto r = registerRigid(v, v, o, nullptr);
    INFO("origin " << c.originMm.x << " start " << s);
    REQUIRE(r.ok());
    const TargetError e = targetRegistrationError(r->movingFromFixed, Mat4(1.0), points);
    const TargetError e0 = targetRegistrationError(o.initialMovingFromFixed, Mat4(1.0), points);
    CAPTURE(e0.meanMm, e.meanMm, e.maxMm, r->evaluations);
    for (const LevelReport& l : r->levels)
      UNSCOPED_INFO("level " << l.level << " spacing " << l.fixedSpacingMm << " samples " << l.samples << " evals "
                             << l.evaluations << " iterations " << l.iterations << " stop: " << l.stopReason
                             << " polish: " << l.polish);
    CHECK(e.maxMm < tol);
    if (c.polish) CHECK(r->levels.back().polish.rfind("applied", 0) == 0);
    WARN((c.symmetric ? "symmetric " : "one-directional ") << (c.polish ? "polished " : "")
         << "self-registration " << c.size << "^3 (" << v.spacingMm().x << " mm voxels), origin " << c.originMm.x
         << " mm, start " << s << ": start error " << e0.meanMm << " mm -> max error " << e.maxMm << " mm ("
         << r->evaluations << " evaluations)");
  }
}

}  // namespace

// The default one-directional metric: 0.030-0.035 mm (0.3-0.4 % of the 9.6 mm voxel,
// docs/RELIABILITY.md), the same with or without the polish. That residue is the estimator's
// own bias, not the optimiser's: the fixed volume's values are binned as they are, the moving
// volume's after resampling, so the two are not treated alike and MI's maximum sits a few
// hundredths of a mm off the identity. Before the sub-voxel sampling offsets
// (sample_lattice.h) the identity was a local minimum and errors were 0.06-0.09 mm.
TEST_CASE("Self-registration from random starts returns the identity to 1 % of a voxel", "[stress][registration]") {
  SelfRegistrationCase c;
  c.toleranceMm = -0.01;
  selfRegistration(c);
}

TEST_CASE("Self-registration at a 1e5 mm origin returns the identity to 1 % of a voxel", "[stress][registration]") {
  SelfRegistrationCase c;
  c.originMm = Vec3(1e5, -1e5, 1e5);
  c.starts = 2;
  c.seed = 11;
  c.toleranceMm = -0.01;
  selfRegistration(c);
}

// The requirement. The symmetric metric (registration.h) has, for a volume against
// itself, a stationary point at exactly the identity; the polish (quadratic_polish.h) finds it
// through the metric's small-scale roughness. Measured 1e-5 - 2e-5 mm; symmetric without the
// polish 0.0015-0.0047 mm; neither, 0.03 mm.
TEST_CASE("Symmetric, polished self-registration returns the identity to 1e-3 mm", "[stress][registration]") {
  SelfRegistrationCase c;
  c.toleranceMm = 1e-3;
  c.symmetric = true;
  c.polish = true;
  selfRegistration(c);
  c.originMm = Vec3(1e5, -1e5, 1e5);
  c.starts = 2;
  c.seed = 11;
  selfRegistration(c);
}

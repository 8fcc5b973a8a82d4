// Issue 15 on the compute path: a 3DRA-like vessel-only phantom (sim/vessel_only.h: vessels of
// the angio phantom in a 100 mm field of view, 97.5 % zeros) registered to the whole-head MR
// phantom of the same head, from representative starts of the 20 degree / 15 mm capture range;
// the registration as it was before the issue failing on the same pair and its verdict flagging
// that; and masks that do not fit refused. The many-start sweep is tools/bench/bench_trust.
#include <catch2/catch.hpp>

#include <cmath>

#include "gpu/gpu_fixture.h"
#include "gpu/registration/registration_fixtures.h"
#include "registration/registration.h"
#include "registration/target_error.h"
#include "sim/vessel_only.h"

using namespace af;
using namespace af::registration;

namespace {
constexpr int kAngioSize = 192;  // 1.07 mm voxels: the 100 mm field of view is 94^3
constexpr int kMrSize = 128;     // 1.9 mm voxels, the whole head

const Volume& vesselOnly() {
  static const Volume v = [] {
    const sim::Phantom& angio = test::cachedPhantom(sim::PhantomKind::Angio, kAngioSize, Mat4(1.0));
    auto r = sim::vesselOnlyVolume(angio, 100.0);
    if (!r.ok()) FAIL(r.error().message);
    return std::move(r).value();
  }();
  return v;
}

// The pair: the vessel-only fixed volume, the MR phantom under the known truth, target points.
struct VesselPair {
  Mat4 truth = test::knownRigid(8.0, 10.0);
  const Volume& fixed = vesselOnly();
  const Volume& moving = test::cachedPhantom(sim::PhantomKind::Mr, kMrSize, truth).volume;
  std::vector<Vec3> points = targetPointsInFixed(fixed);
};

// A start `angleDeg` / `shiftMm` away from the truth, rotated about the fixed volume's centre.
Mat4 startFrom(const Mat4& truth, const Vec3& axis, double angleDeg, const Vec3& direction, double shiftMm) {
  const Vec3 c = vesselOnly().centerWorld();
  return truth * glm::translate(Mat4(1.0), c) *
         rigidFromRotationVector(glm::normalize(axis) * degToRad(angleDeg), glm::normalize(direction) * shiftMm) *
         glm::translate(Mat4(1.0), -c);
}
}  // namespace

TEST_CASE("A vessel-only 3DRA phantom is registered to the whole-head MR within 2 mm from 20 degrees / 15 mm, and confirmed",
          "[gpu][registration][trust]") {
  AF_REQUIRE_GPU();
  const VesselPair pair;
  struct Start { Vec3 axis; double deg; Vec3 dir; double mm; };
  for (const Start& s : {Start{Vec3(1, 0.2, -0.3), 20.0, Vec3(-0.2, 1, 0.5), 15.0},
                         Start{Vec3(-0.4, 0.3, 1), 14.0, Vec3(1, -0.6, 0.3), 12.0}}) {
    RegistrationOptions o;
    o.initialMovingFromFixed = startFrom(pair.truth, s.axis, s.deg, s.dir, s.mm);
    auto r = registerRigid(pair.fixed, pair.moving, o, &test::gpu());
    REQUIRE(r.ok());
    const double tre = targetRegistrationError(r->movingFromFixed, pair.truth, pair.points).meanMm;
    CAPTURE(s.deg, s.mm, tre, r->verdict.detail, r->seconds, r->evaluations);
    CHECK(r->fixedMask == "automatic");
    CHECK(r->fixedMaskFraction < 0.5);
    CHECK(r->searchPoses > 0);
    CHECK(tre < 2.0);
    CHECK(r->verdict.confirmed);
    CHECK(r->verdict.reason == "confirmed");
    CHECK(r->verdict.confidence > 0.5);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("The registration before issue 15 fails on the vessel-only pair, and the verdict flags every failure",
          "[gpu][registration][trust]") {
  AF_REQUIRE_GPU();
  // Plain MI everywhere, no global search (about a second per run): bench_trust --plain found
  // half of the starts ending 12-119 mm from the truth, the report.
  const VesselPair pair;
  int failures = 0;
  for (int k = 0; k < 6; ++k) {
    const double t = double(k) / 5.0;
    RegistrationOptions o;
    o.automaticMasks = false;
    o.globalSearch = false;
    o.sampleCounting = RegistrationOptions::SampleCounting::InsideOnly;
    o.initialMovingFromFixed = startFrom(pair.truth, Vec3(std::cos(3.0 * k), std::sin(3.0 * k), 0.5), 5.0 + 15.0 * t,
                                         Vec3(std::sin(2.0 * k), 0.4, std::cos(2.0 * k)), 5.0 + 10.0 * t);
    auto r = registerRigid(pair.fixed, pair.moving, o, &test::gpu());
    const double tre = r.ok() ? targetRegistrationError(r->movingFromFixed, pair.truth, pair.points).meanMm : 1e9;
    CAPTURE(k, tre, r.ok() ? r->verdict.detail : r.error().message);
    if (tre < 2.0) continue;
    ++failures;
    if (r.ok()) {
      CHECK_FALSE(r->verdict.confirmed);
      CHECK(r->verdict.confidence < 0.5);
    }
  }
  CHECK(failures >= 2);  // the failure this issue is about (if it stops failing, the test has lost its case)
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

TEST_CASE("Masks that are on another grid or empty are refused before any work", "[gpu][registration][trust]") {
  AF_REQUIRE_GPU();
  const sim::Phantom& fixed = test::cachedPhantom(sim::PhantomKind::Angio, 32, Mat4(1.0));
  const sim::Phantom& moving = test::cachedPhantom(sim::PhantomKind::Ct, 32, Mat4(1.0));
  Volume wrongGrid = Volume::create({32, 32, 31}, VoxelType::UInt8, fixed.volume.worldFromVoxel()).value();
  wrongGrid.setStored(0, 1.0);
  RegistrationOptions o;
  o.fixedMask = &wrongGrid;
  auto a = registerRigid(fixed.volume, moving.volume, o, &test::gpu());
  REQUIRE_FALSE(a.ok());
  CHECK(a.error().message.find("fixed mask") != std::string::npos);
  Volume emptyOnMoving = Volume::create(moving.volume.dims(), VoxelType::UInt8, moving.volume.worldFromVoxel()).value();
  o.fixedMask = nullptr;
  o.movingMask = &emptyOnMoving;
  auto b = registerRigid(fixed.volume, moving.volume, o, &test::gpu());
  REQUIRE_FALSE(b.ok());
  CHECK(b.error().message.find("empty") != std::string::npos);
}

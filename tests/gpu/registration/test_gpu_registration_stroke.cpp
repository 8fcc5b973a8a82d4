// Real multimodal MR: stroke_T1 vs stroke_T2 of ../shared/data are co-registered (same grid),
// so after moving the T2 header by a known rigid perturbation P the true movingFromFixed is P.
#include <catch2/catch.hpp>

#include "gpu/gpu_fixture.h"
#include "gpu/registration/registration_fixtures.h"
#include "io/volume_reader.h"
#include "registration/registration.h"
#include "registration/target_error.h"
#include "support/test_paths.h"

using namespace af;
using namespace af::registration;

TEST_CASE("stroke T2 to T1 after a 10 degree / 10 mm header perturbation is recovered within 0.5 mm",
          "[gpu][registration][shared_data]") {
  AF_REQUIRE_SHARED_DATA();
  AF_REQUIRE_GPU();
  auto t1 = io::readVolume(test::sharedDataFile("stroke_T1.nii.gz"));
  auto t2 = io::readVolume(test::sharedDataFile("stroke_T2.nii.gz"));
  REQUIRE(t1.ok());
  REQUIRE(t2.ok());
  // Rotation about the T2 grid centre (a header edit keeps the anatomy near its place).
  const Vec3 c = t2->centerWorld();
  const Mat4 perturbation = glm::translate(Mat4(1.0), c) * test::knownRigid(10.0, 10.0) * glm::translate(Mat4(1.0), -c);
  Volume moving = *t2;
  moving.setWorldFromVoxel(perturbation * t2->worldFromVoxel());
  for (MetricKind metric : {MetricKind::MutualInformation, MetricKind::NormalizedMutualInformation}) {
    RegistrationOptions o;
    o.metric = metric;
    auto r = registerRigid(*t1, moving, o, &test::gpu());
    REQUIRE(r.ok());
    const TargetError e = targetRegistrationError(r->movingFromFixed, perturbation, targetPointsInFixed(*t1));
    CAPTURE(metricKindName(metric), e.meanMm, e.maxMm, r->seconds, r->evaluations);
    CHECK(e.meanMm < 0.5);
    CHECK(r->converged);
  }
  AF_CHECK_NO_VALIDATION_MESSAGES();
}

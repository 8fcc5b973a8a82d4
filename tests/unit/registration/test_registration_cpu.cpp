// Registration on the CPU fallback and the input checks that give clear messages.
#include <catch2/catch.hpp>

#include <limits>

#include "registration/registration.h"
#include "registration/target_error.h"
#include "sim/phantom.h"

using namespace af;
using namespace af::registration;

namespace {
sim::Phantom phantom(sim::PhantomKind kind, int size, const Mat4& movingFromFixed) {
  sim::PhantomOptions o;
  o.kind = kind;
  o.size = size;
  o.movingFromFixed = movingFromFixed;
  return sim::generatePhantom(o).value();
}
Volume ramp(const Dims3& d, const Vec3& spacing) {
  Volume v = Volume::create(d, VoxelType::Float32, Volume::axisAlignedWorldFromVoxel(spacing, Vec3(0.0))).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.data<float>()[i] = float(i % 17);
  return v;
}
}  // namespace

TEST_CASE("The CPU fallback registers a small CT phantom to the 3DRA phantom", "[registration]") {
  const Mat4 truth = rigidFromRotationVector(glm::normalize(Vec3(1, 2, -1)) * degToRad(6.0), Vec3(5, -4, 6));
  const sim::Phantom fixed = phantom(sim::PhantomKind::Angio, 48, Mat4(1.0));
  const sim::Phantom moving = phantom(sim::PhantomKind::Ct, 48, truth);
  RegistrationOptions o;
  o.maxSamplesPerLevel = 1 << 15;
  auto r = registerRigid(fixed.volume, moving.volume, o, nullptr);
  REQUIRE(r.ok());
  CHECK(r->backend == "cpu");
  const TargetError e = targetRegistrationError(r->movingFromFixed, truth, targetPointsInFixed(fixed.volume));
  CAPTURE(e.meanMm, r->evaluations);
  CHECK(e.meanMm < 1.0);  // 4.3 mm voxels
}

TEST_CASE("Inputs that cannot be registered give clear messages", "[registration]") {
  const Volume good = ramp({16, 16, 16}, Vec3(1.0));
  auto slice = validateRegistrationInputs(good, ramp({16, 16, 1}, Vec3(1.0)));
  REQUIRE_FALSE(slice.ok());
  CHECK(slice.error().code == ErrorCode::InvalidArgument);
  CHECK(slice.error().message.find("moving") != std::string::npos);
  CHECK(slice.error().message.find("3-D") != std::string::npos);

  Volume flat = ramp({16, 16, 16}, Vec3(1.0));
  Mat4 zero = flat.worldFromVoxel();
  zero[2] = Vec4(0.0);  // zero spacing along z
  flat.setWorldFromVoxel(zero);
  auto degenerate = validateRegistrationInputs(flat, good);
  REQUIRE_FALSE(degenerate.ok());
  CHECK(degenerate.error().message.find("fixed") != std::string::npos);

  Volume constant = ramp({16, 16, 16}, Vec3(1.0));
  for (int64_t i = 0; i < constant.voxelCount(); ++i) constant.data<float>()[i] = 7.0f;
  auto c = validateRegistrationInputs(good, constant);
  REQUIRE_FALSE(c.ok());
  CHECK(c.error().code == ErrorCode::NumericalFailure);
  CHECK(c.error().message.find("constant") != std::string::npos);

  Volume nan = ramp({16, 16, 16}, Vec3(1.0));
  nan.data<float>()[100] = std::numeric_limits<float>::quiet_NaN();
  auto n = registerRigid(good, nan, RegistrationOptions{}, nullptr);
  REQUIRE_FALSE(n.ok());
  CHECK(n.error().code == ErrorCode::NumericalFailure);
}

TEST_CASE("Registration options are checked", "[registration]") {
  RegistrationOptions o;
  CHECK(validateRegistrationOptions(o).ok());
  o.bins = 2;
  CHECK_FALSE(validateRegistrationOptions(o).ok());
  o = {};
  o.initialMovingFromFixed = glm::scale(Mat4(1.0), Vec3(1.1));
  auto scaled = validateRegistrationOptions(o);
  REQUIRE_FALSE(scaled.ok());
  CHECK(scaled.error().message.find("rigid") != std::string::npos);
  o = {};
  o.maxSamplesPerLevel = 10;
  CHECK_FALSE(validateRegistrationOptions(o).ok());
  CHECK(preAlignmentFromName("com").value() == PreAlignment::CentreOfMass);
  CHECK_FALSE(preAlignmentFromName("magic").ok());
  CHECK(metricKindFromName("nmi").value() == MetricKind::NormalizedMutualInformation);
  CHECK_FALSE(metricKindFromName("mse").ok());
}

// ITK transform files (.tfm): round trip, the LPS direction against a point pair, the rigid
// types other tools write, and refusals of what is not one rigid transform.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/itk_transform.h"
#include "support/test_paths.h"

using namespace af;

namespace {
Mat4 sampleRigid() {
  return rigidFromRotationVector(glm::normalize(Vec3(0.2, -0.4, 0.9)) * degToRad(17.0), Vec3(12.0, -7.5, 3.25));
}
double maxDiff(const Mat4& a, const Mat4& b) {
  double d = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}
std::string tfm(const std::string& type, const std::string& params, const std::string& fixed) {
  return "#Insight Transform File V1.0\n#Transform 0\nTransform: " + type + "\nParameters: " + params +
         "\nFixedParameters: " + fixed + "\n";
}
}  // namespace

TEST_CASE("An ITK transform file round-trips a rigid movingFromFixed", "[io][itk]") {
  const Mat4 t = sampleRigid();
  const std::string dir = test::makeTempDir("itk-tfm");
  REQUIRE(io::writeItkTransformFile(t, dir + "/t.tfm").ok());
  auto back = io::readItkTransformFile(dir + "/t.tfm");
  REQUIRE(back.ok());
  CHECK(maxDiff(*back, t) < 1e-12);
  auto any = io::readRigidTransformAnyFormat(dir + "/t.tfm");
  REQUIRE(any.ok());
  CHECK(maxDiff(*any, t) < 1e-12);
}

TEST_CASE("The ITK file maps the fixed point to the moving point in LPS", "[io][itk]") {
  // Read the written Parameters as ITK does (x' = A x + t, LPS) and check a point pair.
  const Mat4 t = sampleRigid();
  const std::string text = io::itkTransformText(t);
  std::istringstream in(text);
  std::string line, params;
  while (std::getline(in, line))
    if (line.rfind("Parameters:", 0) == 0) params = line.substr(11);
  CHECK(text.find("Transform: AffineTransform_double_3_3") != std::string::npos);
  CHECK(text.find("FixedParameters: 0 0 0") != std::string::npos);
  std::istringstream ps(params);
  double p[12];
  for (double& x : p) REQUIRE(ps >> x);
  const Vec3 fixedRas(30.0, -40.0, 25.0);
  const Vec3 movingRas = transformPoint(t, fixedRas);
  const Vec3 fixedLps(-fixedRas.x, -fixedRas.y, fixedRas.z);
  const Vec3 expectLps(-movingRas.x, -movingRas.y, movingRas.z);
  for (int r = 0; r < 3; ++r) {
    const double got = p[r * 3] * fixedLps.x + p[r * 3 + 1] * fixedLps.y + p[r * 3 + 2] * fixedLps.z + p[9 + r];
    CHECK(got == Approx(expectLps[r]).margin(1e-9));
  }
  // A translation 10 mm to the patient's right (RAS +x) is -10 along LPS x, which points left.
  const std::string shift = io::itkTransformText(glm::translate(Mat4(1.0), Vec3(10.0, 0.0, 0.0)));
  CHECK(shift.find("Parameters: 1 0 0 0 1 0 0 0 1 -10 0 0") != std::string::npos);
}

TEST_CASE("Euler, versor and centred affine ITK transforms read as the same rigid motion", "[io][itk]") {
  // 90 degrees about z (LPS = RAS z) about the centre (10, 0, 0) LPS, then 5 mm along LPS y.
  Mat4 expectLps = glm::translate(Mat4(1.0), Vec3(10.0, 5.0, 0.0)) *
                   glm::rotate(Mat4(1.0), degToRad(90.0), Vec3(0.0, 0.0, 1.0)) *
                   glm::translate(Mat4(1.0), Vec3(-10.0, 0.0, 0.0));
  Mat4 f(1.0);
  f[0][0] = f[1][1] = -1.0;
  const Mat4 expectRas = f * expectLps * f;
  const double half = std::sqrt(0.5);
  const std::string texts[3] = {
      tfm("Euler3DTransform_double_3_3", "0 0 1.5707963267948966 0 5 0", "10 0 0 0"),
      tfm("VersorRigid3DTransform_double_3_3", "0 0 " + std::to_string(half) + " 0 5 0", "10 0 0"),
      tfm("AffineTransform_float_3_3", "0 -1 0 1 0 0 0 0 1 0 5 0", "10 0 0")};
  for (const std::string& text : texts) {
    auto m = io::parseItkTransform(text, "test");
    CAPTURE(text);
    REQUIRE(m.ok());
    CHECK(maxDiff(*m, expectRas) < 1e-5);
  }
}

TEST_CASE("ITK files that are not one rigid transform are refused with the reason", "[io][itk]") {
  auto scaled = io::parseItkTransform(tfm("AffineTransform_double_3_3", "1.1 0 0 0 1 0 0 0 1 0 0 0", "0 0 0"), "'s.tfm'");
  REQUIRE_FALSE(scaled.ok());
  CHECK(scaled.error().message.find("not a rigid transform") != std::string::npos);
  CHECK(scaled.error().message.find("'s.tfm'") != std::string::npos);
  auto mirror = io::parseItkTransform(tfm("AffineTransform_double_3_3", "-1 0 0 0 1 0 0 0 1 0 0 0", "0 0 0"), "m");
  REQUIRE_FALSE(mirror.ok());
  CHECK(mirror.error().message.find("mirror") != std::string::npos);
  auto bspline = io::parseItkTransform(tfm("BSplineTransform_double_3_3", "0 0 0", "0 0 0"), "b");
  REQUIRE_FALSE(bspline.ok());
  CHECK(bspline.error().message.find("not a rigid transform") != std::string::npos);
  auto composite = io::parseItkTransform(tfm("AffineTransform_double_3_3", "1 0 0 0 1 0 0 0 1 0 0 0", "0 0 0") +
                                             "#Transform 1\nTransform: AffineTransform_double_3_3\n",
                                         "c");
  REQUIRE_FALSE(composite.ok());
  CHECK(composite.error().message.find("composite") != std::string::npos);
  auto shortParams = io::parseItkTransform(tfm("AffineTransform_double_3_3", "1 0 0 0 1 0", "0 0 0"), "p");
  REQUIRE_FALSE(shortParams.ok());
  CHECK(shortParams.error().message.find("12 Parameters") != std::string::npos);
  auto notItk = io::parseItkTransform("{\"moving_from_fixed\": []}", "j");
  REQUIRE_FALSE(notItk.ok());
  CHECK(notItk.error().message.find("not an ITK transform file") != std::string::npos);
  auto nan = io::parseItkTransform(tfm("AffineTransform_double_3_3", "1 0 0 0 1 0 0 0 1 nan 0 0", "0 0 0"), "n");
  REQUIRE_FALSE(nan.ok());
}

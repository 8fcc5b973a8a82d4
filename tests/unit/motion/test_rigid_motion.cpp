// The motion check's parametrisation (motion/rigid_motion.h): the world-to-view parameter map
// agrees with the finite motions it linearises, and parametersFromMotion inverts
// motionFromParameters.
#include <catch2/catch.hpp>

#include <random>

#include "geometry/carm_geometry.h"
#include "motion/rigid_motion.h"

using namespace af;
using namespace af::motion;

namespace {

geometry::CarmGeometry viewAt(double primaryDeg, double secondaryDeg, Vec3 iso) {
  geometry::CarmPose p;
  p.primaryDeg = primaryDeg;
  p.secondaryDeg = secondaryDeg;
  p.isocenterMm = iso;
  p.detectorWidthPx = p.detectorHeightPx = 256;
  return geometry::computeCarmGeometry(p).value();
}

double largestPointDifference(const Mat4& a, const Mat4& b) {
  double worst = 0.0;
  for (double x : {-80.0, 80.0})
    for (double y : {-80.0, 80.0})
      for (double z : {-80.0, 80.0}) worst = std::max(worst, glm::length(transformPoint(a, {x, y, z}) - transformPoint(b, {x, y, z})));
  return worst;
}

}  // namespace

TEST_CASE("motion: the view frame is the detector's u, v and the central ray about the isocentre") {
  const geometry::CarmGeometry g = viewAt(0.0, 0.0, Vec3(5.0, -3.0, 2.0));
  const MotionFrame f = viewFrame(g);
  // DESIGN.md: at primary = secondary = 0, u = -x, v = -z, the source on -y, the ray along +y.
  CHECK(glm::length(f.axes[0] - Vec3(-1, 0, 0)) < 1e-12);
  CHECK(glm::length(f.axes[1] - Vec3(0, 0, -1)) < 1e-12);
  CHECK(glm::length(f.axes[2] - Vec3(0, 1, 0)) < 1e-12);
  CHECK(glm::length(f.centreMm - Vec3(5.0, -3.0, 2.0)) < 1e-12);
  // A translation of 2 mm along the view's u axis moves points by -2 mm in x.
  const Mat4 m = motionFromParameters({0, 0, 0, 2.0, 0, 0}, f);
  CHECK(glm::length(transformPoint(m, Vec3(1, 2, 3)) - Vec3(-1, 2, 3)) < 1e-12);
  // 90 degrees about the view's w (= world +y) about the isocentre.
  const Mat4 r = motionFromParameters({0, 0, 90.0, 0, 0, 0}, f);
  const Vec3 moved = transformPoint(r, f.centreMm + Vec3(10, 0, 0));
  CHECK(glm::length(moved - (f.centreMm + Vec3(0, 0, -10))) < 1e-9);  // Ry(90): x -> -z
}

TEST_CASE("motion: parametersFromMotion inverts motionFromParameters") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const MotionFrame f = viewFrame(viewAt(37.0, -21.0, Vec3(3, 4, -5)));
  for (int i = 0; i < 200; ++i) {
    const MotionParameters p{170 * u(rng), 170 * u(rng), 170 * u(rng), 50 * u(rng), 50 * u(rng), 50 * u(rng)};
    const double angle = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (angle >= 179.0) continue;
    const MotionParameters back = parametersFromMotion(motionFromParameters(p, f), f);
    for (int k = 0; k < 6; ++k) CHECK(back[size_t(k)] == Approx(p[size_t(k)]).margin(1e-7));
  }
  const MotionParameters none = parametersFromMotion(Mat4(1.0), f);
  for (double v : none) CHECK(v == 0.0);
}

TEST_CASE("motion: the world-to-view parameter map matches finite motions to first order") {
  const MotionFrame world = worldFrame(Vec3(1.0, -7.0, 12.0));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& [primary, secondary] : {std::pair{0.0, 0.0}, {90.0, 0.0}, {-35.0, 25.0}, {120.0, -40.0}}) {
    const MotionFrame view = viewFrame(viewAt(primary, secondary, Vec3(-4.0, 6.0, 3.0)));
    const ParameterMap a = viewFromWorldParameters(view, world);
    for (int trial = 0; trial < 20; ++trial) {
      for (double scale : {1e-2, 1e-3}) {
        MotionParameters pw{};
        for (double& v : pw) v = scale * u(rng);
        MotionParameters pv{};
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c) pv[size_t(r)] += a[size_t(r)][size_t(c)] * pw[size_t(c)];
        // Second order: the difference shrinks with the square of the scale (points at 140 mm).
        const double d = largestPointDifference(motionFromParameters(pw, world), motionFromParameters(pv, view));
        CHECK(d < 40.0 * scale * scale + 1e-12);
      }
    }
  }
}

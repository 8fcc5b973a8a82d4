// The fly-through along a centreline: position and direction on straight, circular and helical
// polylines against their closed forms; the up vector transported without spin (constant on a
// planar curve, turning against the Frenet frame by the torsion integral on a helix); motion
// forwards and backwards stopping at the ends; bad polylines refused.
#include <catch2/catch.hpp>

#include <cmath>

#include "angioscopy/fly_through.h"

using namespace af;
using namespace af::angioscopy;

TEST_CASE("fly-through on a straight line and a circle", "[angioscopy][fly]") {
  const FlyThrough line = FlyThrough::create({{0, 0, 0}, {10, 0, 0}, {30, 0, 0}}, {0.3, 0.2, 1.0}).value();
  CHECK(line.lengthMm() == Approx(30.0));
  const CameraPose p = line.poseAt(12.5);
  CHECK(glm::length(p.positionMm - Vec3(12.5, 0, 0)) < 1e-12);
  CHECK(glm::length(p.forward - Vec3(1, 0, 0)) < 1e-12);
  CHECK(glm::length(p.up - glm::normalize(Vec3(0, 0.2, 1.0))) < 1e-12);

  std::vector<Vec3> circle;
  const double radius = 20.0;
  const int n = 400;
  for (int i = 0; i <= n; ++i) {
    const double a = 1.5 * M_PI * i / n;
    circle.push_back({radius * std::cos(a), radius * std::sin(a), 5.0});
  }
  const FlyThrough arc = FlyThrough::create(circle, {0, 0, 1}, 0.5).value();
  for (double s = 2.0; s < arc.lengthMm() - 2.0; s += 3.7) {
    const CameraPose q = arc.poseAt(s);
    const double a = std::atan2(q.positionMm.y, q.positionMm.x);
    CHECK(std::hypot(q.positionMm.x, q.positionMm.y) == Approx(radius).margin(0.02));  // chord sag of the polyline
    const Vec3 tangent(-std::sin(a), std::cos(a), 0.0);
    CHECK(glm::dot(q.forward, tangent) > std::cos(1e-3));
    CHECK(glm::length(q.up - Vec3(0, 0, 1)) < 1e-9);  // planar: no spin at all
  }
}

TEST_CASE("fly-through up vector on a helix turns by the torsion integral", "[angioscopy][fly]") {
  const double a = 6.0, c = 2.0, speed = std::sqrt(a * a + c * c), torsion = c / (a * a + c * c);
  std::vector<Vec3> helix;
  const int n = 4000;
  const double turns = 2.0;
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * M_PI * turns * i / n;
    helix.push_back({a * std::cos(t), a * std::sin(t), c * t});
  }
  // Frenet frame at parameter t: N = -(cos t, sin t, 0), B = T x N.
  auto frenet = [&](double t, Vec3& T, Vec3& N, Vec3& B) {
    T = glm::normalize(Vec3(-a * std::sin(t), a * std::cos(t), c));
    N = -Vec3(std::cos(t), std::sin(t), 0.0);
    B = glm::cross(T, N);
  };
  Vec3 T, N, B;
  frenet(0.0, T, N, B);
  const FlyThrough fly = FlyThrough::create(helix, N, 0.2).value();
  Vec3 previousUp = fly.poseAt(0.0).up;
  for (int k = 1; k <= 40; ++k) {
    const double s = fly.lengthMm() * k / 41.0, t = s / speed;
    const CameraPose p = fly.poseAt(s);
    frenet(t, T, N, B);
    CHECK(std::abs(glm::dot(p.up, p.forward)) < 1e-9);
    // The rotation-minimising frame: up = cos(theta) N + sin(theta) B with theta = -torsion s.
    const double angle = std::atan2(glm::dot(p.up, B), glm::dot(p.up, N));
    const double wrapped = std::remainder(angle + torsion * s, 2.0 * M_PI);  // angles modulo a turn
    CHECK(std::abs(wrapped) < 0.01);
    CHECK(glm::dot(p.up, previousUp) > 0.9);  // continuous, never flips
    previousUp = p.up;
  }
}

TEST_CASE("fly-through motion forwards and backwards, and bad polylines", "[angioscopy][fly]") {
  FlyThrough fly = FlyThrough::create({{0, 0, 0}, {0, 10, 0}}, {0, 0, 1}).value();
  CHECK(fly.advance(4.0, 1.0).positionMm.y == Approx(4.0));
  CHECK(fly.advance(4.0, 2.0).positionMm.y == Approx(10.0));  // stops at the end
  CHECK(fly.advance(-3.0, 1.0).positionMm.y == Approx(7.0));  // backwards
  CHECK(fly.advance(-100.0, 1.0).positionMm.y == Approx(0.0));
  CHECK(fly.advance(std::nan(""), 1.0).positionMm.y == Approx(0.0));
  CHECK_FALSE(FlyThrough::create({{1, 2, 3}}, {0, 0, 1}).ok());
  CHECK_FALSE(FlyThrough::create({{1, 2, 3}, {1, 2, 3}}, {0, 0, 1}).ok());
  CHECK_FALSE(FlyThrough::create({{0, 0, 0}, {std::nan(""), 0, 0}}, {0, 0, 1}).ok());
  // Up along the vessel: a perpendicular is chosen.
  const FlyThrough along = FlyThrough::create({{0, 0, 0}, {0, 0, 5}}, {0, 0, 1}).value();
  CHECK(std::abs(glm::dot(along.poseAt(1.0).up, Vec3(0, 0, 1))) < 1e-12);
}

// The physically based endoscopic camera: 10,000 scripted steps pushing into the walls never put
// the camera in a voxel at or above the opacity limit (nor in a trilinear cell touching one);
// friction grows near the wall so the camera slows there; the torque turns it; a forward push
// flies it down the lumen; bad bodies and starts are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "angioscopy/camera_physics.h"
#include "tube_wall.h"

using namespace af;
using namespace af::angioscopy;

namespace {

struct Scene {
  test::TubeSpec spec;
  Volume tube;
  OpacityField field;
  Scene() : tube(test::makeTubeVolume(spec)), field(OpacityField::create(tube, test::tubeWallFunction(400.0, 4.0)).value()) {}
};

CameraState onAxis(double x) {
  CameraState s;
  s.positionMm = Vec3(x, 0.0, 0.0);
  s.forward = Vec3(1.0, 0.0, 0.0);
  s.up = Vec3(0.0, 0.0, 1.0);
  return s;
}

// The opacity of the voxel nearest a point.
double nearestVoxelOpacity(const OpacityField& f, const Vec3& p) {
  const Vec3 v = f.voxelOf(p);
  return f.voxelOpacity(int64_t(std::lround(v.x)), int64_t(std::lround(v.y)), int64_t(std::lround(v.z)));
}

}  // namespace

TEST_CASE("10,000 steps pushing into the walls never enter an opaque voxel", "[angioscopy][physics]") {
  Scene scene;
  CameraBody body;
  CameraPhysics cam = CameraPhysics::create(scene.field, body, onAxis(0.0)).value();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int contacts = 0;
  double worstCell = 0.0, worstNearest = 0.0;
  Vec3 push(0.0, 400.0, 0.0);
  for (int i = 0; i < 10000; ++i) {
    if (i % 50 == 0) push = Vec3(60.0 * u(rng), 600.0 * u(rng), 600.0 * u(rng));  // hard, mostly sideways
    CameraInput in;
    in.forceLocal = push;
    in.torqueLocal = Vec3(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    const StepReport r = cam.step(in, i % 7 == 0 ? 0.1 : 1.0 / 60.0);  // some long steps too
    contacts += r.contact ? 1 : 0;
    const Vec3 p = cam.state().positionMm;
    REQUIRE(scene.field.contains(p));
    worstCell = std::max(worstCell, scene.field.cellOpacity(p));
    worstNearest = std::max(worstNearest, nearestVoxelOpacity(scene.field, p));
    REQUIRE(std::abs(glm::length(cam.state().forward) - 1.0) < 1e-9);
    REQUIRE(std::abs(glm::dot(cam.state().forward, cam.state().up)) < 1e-9);
  }
  INFO("contacts " << contacts << ", worst cell opacity " << worstCell << ", nearest voxel " << worstNearest);
  CHECK(contacts > 500);  // it really pushed into the walls
  CHECK(worstCell < body.opacityLimit);
  CHECK(worstNearest < body.opacityLimit);
}

TEST_CASE("friction grows near the wall, so the camera slows there", "[angioscopy][physics]") {
  Scene scene;
  CameraBody body;
  CameraPhysics cam = CameraPhysics::create(scene.field, body, onAxis(0.0)).value();
  CHECK(cam.localOpacity() < 1e-6);
  // A steady push sideways: the speed peaks in the clear lumen and falls before the wall.
  CameraInput in;
  in.forceLocal = Vec3(0.0, 20.0, 0.0);  // along up = +z, towards the wall at z = 2.5
  double peak = 0.0, last = 0.0, peakFriction = 1e9, lastFriction = 0.0;
  for (int i = 0; i < 600; ++i) {
    const StepReport r = cam.step(in, 1.0 / 120.0);
    const double speed = glm::length(cam.state().velocityMmPerS);
    if (r.contact) break;
    if (cam.state().positionMm.z < 1.0) {
      peak = std::max(peak, speed);
      peakFriction = std::min(peakFriction, r.friction);
    }
    last = speed;
    lastFriction = r.friction;
  }
  INFO("peak speed " << peak << " mm/s, last before contact " << last << "; friction " << peakFriction << " -> "
                     << lastFriction);
  CHECK(peakFriction == Approx(body.baseFriction));
  CHECK(lastFriction > 5.0 * body.baseFriction);
  CHECK(last < 0.5 * peak);
  CHECK(cam.state().positionMm.z < scene.spec.radiusMm);
}

TEST_CASE("a forward push flies the camera down the lumen; a torque turns it", "[angioscopy][physics]") {
  Scene scene;
  CameraPhysics cam = CameraPhysics::create(scene.field, {}, onAxis(-15.0)).value();
  CameraInput in;
  in.forceLocal = Vec3(0.0, 0.0, 10.0);
  for (int i = 0; i < 300; ++i) cam.step(in, 1.0 / 60.0);
  CHECK(cam.state().positionMm.x > -10.0);
  CHECK(std::hypot(cam.state().positionMm.y, cam.state().positionMm.z) < 1e-9);
  // A yaw torque about up turns forward about +z; angular friction stops it.
  CameraInput turn;
  turn.torqueLocal = Vec3(0.0, 0.0, 0.0);
  turn.torqueLocal.y = 2.0;
  for (int i = 0; i < 30; ++i) cam.step(turn, 1.0 / 60.0);
  for (int i = 0; i < 600; ++i) cam.step({}, 1.0 / 60.0);
  const Vec3 f = cam.state().forward;
  CHECK(std::abs(f.z) < 1e-9);      // still level
  CHECK(std::abs(f.y) > 0.05);      // turned
  CHECK(glm::length(cam.state().angularVelocityLocal) < 1e-3);
}

TEST_CASE("camera bodies and starts are checked", "[angioscopy][physics]") {
  Scene scene;
  CHECK_FALSE(CameraPhysics::create(scene.field, {}, onAxis(0.0 + 0.0)).value().teleport(Vec3(0, 0, 4.0), {1, 0, 0}, {0, 0, 1}).ok());
  CameraState inWall = onAxis(0.0);
  inWall.positionMm.z = 4.0;
  CHECK_FALSE(CameraPhysics::create(scene.field, {}, inWall).ok());
  CameraState outside = onAxis(100.0);
  CHECK_FALSE(CameraPhysics::create(scene.field, {}, outside).ok());
  CameraState parallel = onAxis(0.0);
  parallel.up = parallel.forward;
  CHECK_FALSE(CameraPhysics::create(scene.field, {}, parallel).ok());
  CameraBody body;
  body.mass = 0.0;
  CHECK_FALSE(CameraPhysics::create(scene.field, body, onAxis(0.0)).ok());
  body = {};
  body.opacityLimit = 0.0;
  CHECK_FALSE(CameraPhysics::create(scene.field, body, onAxis(0.0)).ok());
}

// The physically based endoscopic camera (seed 002, after Turner et al.): input from a mouse, the
// keyboard or any 6-degree-of-freedom device arrives as a force and a torque in the camera's
// frame (x right, y up, z forward) acting on a body with mass and moment of inertia, slowed by
// viscous friction whose coefficient grows with the opacity around the camera, so the camera
// slows as it nears a wall. It never enters an opaque region: a move is walked in sub-steps of a
// quarter voxel, and it stops at the last point whose trilinear cell holds no voxel with opacity
// at or above the limit (opacity_field.h); the velocity into the wall is removed and the rest of
// the move slides along it.
//
// Integration (semi-implicit, stable for any dt): v' = (v + F/m dt) / (1 + c dt),
// c = baseFriction + wallFriction * o, o the largest opacity at the probe points (the centre and
// six points probeRadiusMm away along the camera axes); x' = x + v' dt. The same for the angular
// velocity with the torque, the moment of inertia and the friction coefficients.
#pragma once

#include "angioscopy/opacity_field.h"
#include "geometry/camera.h"

namespace af::angioscopy {

struct CameraBody {
  double mass = 1.0;             // force / (mm/s^2)
  double inertia = 1.0;          // torque / (rad/s^2)
  double baseFriction = 1.0;     // 1/s: the drag in a clear lumen
  double wallFriction = 30.0;    // 1/s at opacity 1 around the camera
  double angularFriction = 4.0;  // 1/s
  double probeRadiusMm = 1.0;
  double opacityLimit = 0.5;     // (0, 1]: voxels at or above it are walls
};
Status validateCameraBody(const CameraBody& body);

struct CameraInput {
  Vec3 forceLocal{0.0};   // x right, y up, z forward
  Vec3 torqueLocal{0.0};  // about the same axes (right-handed)
};

struct CameraState {
  Vec3 positionMm{0.0};
  Vec3 forward{0.0, 1.0, 0.0}, up{0.0, 0.0, 1.0};  // orthonormal
  Vec3 velocityMmPerS{0.0};                        // world
  Vec3 angularVelocityLocal{0.0};                  // rad/s about the camera axes
};

struct StepReport {
  bool contact = false;     // the move was stopped or deflected by a wall
  double friction = 0.0;    // the coefficient c used (1/s)
  double movedMm = 0.0;
};

class CameraPhysics {
 public:
  // Refuses a start inside or touching an opaque region, or outside the volume.
  static Result<CameraPhysics> create(const OpacityField& field, const CameraBody& body, const CameraState& start);

  StepReport step(const CameraInput& input, double dtSeconds);
  const CameraState& state() const { return state_; }
  // Whether a point is free: inside the grid and no voxel of its trilinear cell is a wall.
  bool isFree(const Vec3& worldMm) const;
  double localOpacity() const;  // o at the current pose

  // The endoscopic camera at the current pose.
  geometry::PinholeParams view(double fovDeg, int width, int height, double nearMm) const;
  // Places the camera (keeping its velocities at zero); refused when the point is not free.
  Status teleport(const Vec3& positionMm, const Vec3& forward, const Vec3& up);

 private:
  CameraPhysics(const OpacityField& field, const CameraBody& body) : field_(&field), body_(body) {}
  double opacityAround(const Vec3& positionMm) const;
  // Walks from `from` by `move`; returns the free point reached and whether a wall stopped it.
  Vec3 walk(const Vec3& from, const Vec3& move, bool& blocked) const;

  const OpacityField* field_;
  CameraBody body_;
  CameraState state_;
};

}  // namespace af::angioscopy

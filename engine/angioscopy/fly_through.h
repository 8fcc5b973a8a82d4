// The fly-through along a vessel centreline (seed 002's navigation, centrelines from the vessel
// analysis): the camera rides a polyline in world mm, parametrised by arc length s, looking
// along the smoothed tangent, its up vector carried along by parallel transport (the
// rotation-minimising frame of double reflection, Wang et al. 2008) so the view does not spin
// about the vessel, forwards or backwards at a speed the user sets.
//
// Position P(s): linear along the polyline. Direction: the unit chord from P(s - L) to P(s + L)
// (L = lookAheadMm, clamped to the ends), so the view turns smoothly at the vertices. Up: the
// frame is transported vertex to vertex by double reflection, then made orthogonal to the
// direction at s; at s = 0 it is the given up vector (made orthogonal to the first direction).
#pragma once

#include <vector>

#include "core/input_range.h"
#include "core/math.h"
#include "core/result.h"
#include "geometry/camera.h"

namespace af::angioscopy {

struct CameraPose {
  Vec3 positionMm{0.0}, forward{0.0, 1.0, 0.0}, up{0.0, 0.0, 1.0};
};

// The flight a user gives (docs/INPUT_RANGES.md; `fly --look-ahead-mm`, `--speed-mm-per-s`,
// `--fps`, `--max-frames`).
inline constexpr InputRange kLookAheadMmRange{0.0, 1e4, "mm",
                                              "the view direction's chord half-length: 0 is the tangent, 10 m is "
                                              "longer than any path"};
inline constexpr InputRange kFlySpeedMmPerSRange{-1e4, 1e4, "mm/s",
                                                 "negative flies backwards; 10 m/s crosses any vessel tree in a frame"};
inline constexpr InputRange kFlyFpsRange{0.1, 1000.0, "frames/s", "a frame every 10 s to a thousand a second"};
inline constexpr InputRange kFlyMaxFramesRange{1.0, 100000.0, "frames",
                                               "each frame is a PNG in the output folder; about 2 hours at 15 "
                                               "frames/s",
                                               true};

class FlyThrough {
 public:
  // At least two distinct points, finite; lookAheadMm in kLookAheadMmRange (above).
  static Result<FlyThrough> create(const std::vector<Vec3>& pointsMm, const Vec3& initialUp, double lookAheadMm = 1.0);

  double lengthMm() const { return arc_.back(); }
  // The pose at arc length s (clamped to [0, length]).
  CameraPose poseAt(double sMm) const;

  // The user's motion: s advances by speed * dt (negative speed flies backwards) and stops at
  // the ends; returns the new pose.
  CameraPose advance(double speedMmPerS, double dtSeconds);
  double position() const { return s_; }
  void seek(double sMm);

 private:
  FlyThrough() = default;
  Vec3 pointAt(double s) const;
  std::vector<Vec3> points_;
  std::vector<double> arc_;     // cumulative length at each point
  std::vector<Vec3> upAt_;      // transported up vector at each point (orthogonal to its segment)
  double lookAheadMm_ = 1.0, s_ = 0.0;
};

}  // namespace af::angioscopy

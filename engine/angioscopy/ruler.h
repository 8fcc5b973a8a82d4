// A ruler between two picked points (seed 002): each end is the wall point where the ray
// through a pixel is stopped by accumulated opacity (picking.h); dragging an end re-picks along
// the new ray, so the ends follow the vessel wall. Its length is in world mm.
#pragma once

#include <array>

#include "angioscopy/picking.h"
#include "geometry/camera.h"

namespace af::angioscopy {

struct RulerEnd {
  Vec3 rayOriginMm{0.0}, rayDirection{0.0, 0.0, 1.0};
  double nearMm = 0.0;
  PickResult pick;
};

class Ruler {
 public:
  // Both ends must hit a wall; the message names the end that does not.
  // Rays from their origins (distances measured from there), each starting at its near distance.
  static Result<Ruler> create(const OpacityField& field, const PickSettings& settings, const geometry::Ray& a, double nearA,
                              const geometry::Ray& b, double nearB);
  // From two pixel centres of a camera's view (rays from the eye, clipped at its near distance).
  static Result<Ruler> fromPixels(const OpacityField& field, const PickSettings& settings,
                                  const geometry::Camera& camera, const Vec2& pixelA, const Vec2& pixelB);

  // Moves end 0 or 1 onto the wall along a new ray; when that ray hits no wall the end stays
  // where it was and the error says so.
  Status drag(const OpacityField& field, int end, const geometry::Ray& ray, double nearMm);
  Status dragToPixel(const OpacityField& field, int end, const geometry::Camera& camera, const Vec2& pixel);

  const RulerEnd& end(int i) const { return ends_[size_t(i)]; }
  double lengthMm() const { return glm::length(ends_[1].pick.pointMm - ends_[0].pick.pointMm); }

 private:
  Ruler() = default;
  PickSettings settings_;
  std::array<RulerEnd, 2> ends_;
};

}  // namespace af::angioscopy

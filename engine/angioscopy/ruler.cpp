#include "angioscopy/ruler.h"

#include <string>

namespace af::angioscopy {

namespace {

Result<RulerEnd> pickEnd(const OpacityField& field, const PickSettings& s, const geometry::Ray& ray, double nearMm, int index) {
  RulerEnd e;
  e.rayOriginMm = ray.originMm;
  e.rayDirection = ray.direction;
  e.nearMm = nearMm;
  AF_ASSIGN(e.pick, pickAlongRay(field, ray.originMm, ray.direction, nearMm, s));
  if (!e.pick.hit)
    return makeError(ErrorCode::InvalidArgument, "ruler end " + std::to_string(index + 1) +
                                                     ": its ray reaches no wall (accumulated opacity stays below " +
                                                     std::to_string(s.opacityThreshold) + ")");
  return e;
}

}  // namespace

Result<Ruler> Ruler::create(const OpacityField& field, const PickSettings& settings, const geometry::Ray& a, double nearA,
                            const geometry::Ray& b, double nearB) {
  Ruler r;
  r.settings_ = settings;
  AF_ASSIGN(r.ends_[0], pickEnd(field, settings, a, nearA, 0));
  AF_ASSIGN(r.ends_[1], pickEnd(field, settings, b, nearB, 1));
  return r;
}

Result<Ruler> Ruler::fromPixels(const OpacityField& field, const PickSettings& settings, const geometry::Camera& camera,
                                const Vec2& pixelA, const Vec2& pixelB) {
  const geometry::RayGrid g = camera.rayGrid();
  return create(field, settings, {g.origin(pixelA.x, pixelA.y), glm::normalize(g.direction(pixelA.x, pixelA.y))},
                g.nearMm, {g.origin(pixelB.x, pixelB.y), glm::normalize(g.direction(pixelB.x, pixelB.y))}, g.nearMm);
}

Status Ruler::drag(const OpacityField& field, int end, const geometry::Ray& ray, double nearMm) {
  if (end != 0 && end != 1) return makeError(ErrorCode::InvalidArgument, "a ruler has ends 0 and 1");
  AF_ASSIGN(RulerEnd moved, pickEnd(field, settings_, ray, nearMm, end));
  ends_[size_t(end)] = moved;
  return {};
}

Status Ruler::dragToPixel(const OpacityField& field, int end, const geometry::Camera& camera, const Vec2& pixel) {
  const geometry::RayGrid g = camera.rayGrid();
  return drag(field, end, {g.origin(pixel.x, pixel.y), glm::normalize(g.direction(pixel.x, pixel.y))}, g.nearMm);
}

}  // namespace af::angioscopy

#include "geometry/camera.h"

#include <cmath>
#include <string>

namespace af::geometry {

Ray RayGrid::ray(double i, double j) const {
  const Vec3 d = glm::normalize(direction(i, j));
  return {origin(i, j) + nearMm * d, d};
}

RayGrid resampleRayGrid(const RayGrid& g, const PixelRegion& region, int targetWidth, int targetHeight) {
  // Native position of target pixel a: x = x0 - 1/2 + (a + 1/2) sx, sx = width / targetW.
  const double sx = region.width / double(targetWidth), sy = region.height / double(targetHeight);
  const double x = region.x0 - 0.5 + 0.5 * sx, y = region.y0 - 0.5 + 0.5 * sy;
  RayGrid r = g;
  r.origin00 = g.origin(x, y);
  r.direction00 = g.direction(x, y);
  r.originDi = g.originDi * sx;
  r.originDj = g.originDj * sy;
  r.directionDi = g.directionDi * sx;
  r.directionDj = g.directionDj * sy;
  return r;
}

namespace {

Mat4 fromRows(const Vec4& r0, const Vec4& r1, const Vec4& r2, const Vec4& r3) {
  return glm::transpose(Mat4(r0, r1, r2, r3));
}

// Shared by the pinhole and orthographic cameras: f = D/|D|, r = normalize(f x U), u = r x f.
Status viewBasis(const Vec3& direction, const Vec3& up, Vec3& f, Vec3& r, Vec3& u) {
  if (!allFinite(direction) || !allFinite(up)) return makeError(ErrorCode::InvalidArgument, "camera direction and up must be finite");
  if (glm::length(direction) < 1e-12) return makeError(ErrorCode::InvalidArgument, "camera direction must not be zero");
  f = glm::normalize(direction);
  const Vec3 side = glm::cross(f, up);
  if (glm::length(side) < 1e-9 * std::max(1.0, glm::length(up)))
    return makeError(ErrorCode::InvalidArgument, "camera up vector must not be zero or parallel to the view direction");
  r = glm::normalize(side);
  u = glm::cross(r, f);
  return {};
}

Status validateSize(int width, int height) {
  AF_TRY(checkRange(width, kCameraPxRange, "image width"));
  return checkRange(height, kCameraPxRange, "image height");
}

}  // namespace

RayGrid CarmCamera::rayGrid() const {
  RayGrid r;
  r.origin00 = g_.sourceWorld;
  r.direction00 = pixelToDetectorPointWorld(g_, {0.0, 0.0}) - g_.sourceWorld;
  r.directionDi = g_.detectorUWorld * g_.pixelPitchMm.x;
  r.directionDj = g_.detectorVWorld * g_.pixelPitchMm.y;
  return r;
}

Mat4 CarmCamera::clipFromWorld(double nearMm, double farMm) const {
  // Rows x, y and w of the geometry's own clip matrix; depth rebuilt for this near/far.
  const Mat4 t = glm::transpose(g_.clipFromWorld);
  const Vec4 rowDepth = t[3];
  const double kz = farMm / (farMm - nearMm);
  return fromRows(t[0], t[1], kz * (rowDepth - Vec4(0.0, 0.0, 0.0, nearMm)), rowDepth);
}

Result<PinholeCamera> PinholeCamera::create(const PinholeParams& p) {
  PinholeCamera c;
  AF_TRY(validateSize(p.width, p.height));
  if (!allFinite(p.eyeMm)) return makeError(ErrorCode::InvalidArgument, "camera eye must be finite");
  AF_TRY(checkRange(p.fovDeg, kFovDegRange, "field of view"));
  if (!(p.nearMm >= 0.0 && p.nearMm < 1e6)) return makeError(ErrorCode::InvalidArgument, "near plane must be in [0, 1e6) mm");
  if (!(std::abs(p.shiftPx) <= 4.0 * p.width))
    return makeError(ErrorCode::InvalidArgument, "principal point shift must be finite and within 4 image widths");
  AF_TRY(viewBasis(p.direction, p.up, c.f_, c.r_, c.u_));
  c.p_ = p;
  c.s_ = 2.0 * std::tan(0.5 * degToRad(p.fovDeg)) / double(p.height);
  return c;
}

RayGrid PinholeCamera::rayGrid() const {
  RayGrid g;
  g.origin00 = p_.eyeMm;
  g.direction00 = f_ - (0.5 * (p_.width - 1) + p_.shiftPx) * s_ * r_ + 0.5 * (p_.height - 1) * s_ * u_;
  g.directionDi = s_ * r_;
  g.directionDj = -s_ * u_;
  g.nearMm = p_.nearMm;
  return g;
}

Mat4 PinholeCamera::clipFromWorld(double nearMm, double farMm) const {
  // d = (x - E).f; pixel i = (W-1)/2 + a / s with a = (x - E).r / d, so x_ndc = 2 (i + 1/2) / W - 1
  // = 2 a / (s W); y_ndc = -2 b / (s H) with b = (x - E).u / d (Vulkan's y points down). A shifted
  // principal point (i = (W-1)/2 + shift + a / s) adds 2 shift / W to x_ndc, i.e. that times d.
  const Vec4 rowDepth(f_, -glm::dot(f_, p_.eyeMm));
  const Vec4 rowX = Vec4(r_, -glm::dot(r_, p_.eyeMm)) * (2.0 / (s_ * p_.width)) + rowDepth * (2.0 * p_.shiftPx / p_.width);
  const Vec4 rowY = Vec4(u_, -glm::dot(u_, p_.eyeMm)) * (-2.0 / (s_ * p_.height));
  const double kz = farMm / (farMm - nearMm);
  return fromRows(rowX, rowY, kz * (rowDepth - Vec4(0.0, 0.0, 0.0, nearMm)), rowDepth);
}

Result<OrthographicCamera> OrthographicCamera::create(const OrthographicParams& p) {
  OrthographicCamera c;
  AF_TRY(validateSize(p.width, p.height));
  if (!allFinite(p.centerMm)) return makeError(ErrorCode::InvalidArgument, "camera centre must be finite");
  if (!(p.pixelMm > 1e-6 && p.pixelMm < 1e3))
    return makeError(ErrorCode::InvalidArgument, "orthographic pixel size must be in (1e-6, 1e3) mm");
  if (!(p.backMm >= 0.0 && p.backMm < 1e7)) return makeError(ErrorCode::InvalidArgument, "orthographic back distance must be in [0, 1e7) mm");
  AF_TRY(viewBasis(p.direction, p.up, c.f_, c.r_, c.u_));
  c.p_ = p;
  return c;
}

RayGrid OrthographicCamera::rayGrid() const {
  RayGrid g;
  g.origin00 = p_.centerMm - p_.backMm * f_ - 0.5 * (p_.width - 1) * p_.pixelMm * r_ +
               0.5 * (p_.height - 1) * p_.pixelMm * u_;
  g.originDi = p_.pixelMm * r_;
  g.originDj = -p_.pixelMm * u_;
  g.direction00 = f_;
  return g;
}

Mat4 OrthographicCamera::clipFromWorld(double nearMm, double farMm) const {
  const Vec3 c = p_.centerMm, eye = viewPoint();
  const Vec4 rowX = Vec4(r_, -glm::dot(r_, c)) * (2.0 / (p_.pixelMm * p_.width));
  const Vec4 rowY = Vec4(u_, -glm::dot(u_, c)) * (-2.0 / (p_.pixelMm * p_.height));
  const Vec4 rowZ = (Vec4(f_, -glm::dot(f_, eye)) - Vec4(0.0, 0.0, 0.0, nearMm)) / (farMm - nearMm);
  return fromRows(rowX, rowY, rowZ, Vec4(0.0, 0.0, 0.0, 1.0));
}

Result<std::unique_ptr<Camera>> makeOrbitCamera(const OrbitParams& p) {
  if (!allFinite(p.centerMm)) return makeError(ErrorCode::InvalidArgument, "orbit camera centre must be finite");
  AF_TRY(checkRange(p.azimuthDeg, kOrbitTurnDegRange, "azimuth_deg"));
  AF_TRY(checkRange(p.elevationDeg, kOrbitElevationDegRange, "elevation_deg"));
  AF_TRY(checkRange(p.rollDeg, kOrbitTurnDegRange, "roll_deg"));
  AF_TRY(checkRange(p.distanceMm, kOrbitDistanceMmRange, "distance_mm"));
  if (!(p.fitRadiusMm > 0.0 && p.fitRadiusMm < 1e6)) return makeError(ErrorCode::InvalidArgument, "orbit fit radius must be in (0, 1e6) mm");
  // The eye's direction from the centre: anterior (+y) turned by azimuth about +z and raised by
  // elevation towards +z; the camera looks back at the centre with up +z (rolled).
  const double az = degToRad(p.azimuthDeg), el = degToRad(p.elevationDeg);
  const Vec3 eyeDirection = transformVector(rotationZ(az), {0.0, std::cos(el), std::sin(el)});
  const Vec3 forward = -eyeDirection;
  const Vec3 up = transformVector(rotationZ(az), {0.0, -std::sin(el), std::cos(el)});
  const Vec3 rolledUp = transformVector(glm::dmat4(glm::rotate(Mat4(1.0), degToRad(p.rollDeg), forward)), up);
  if (p.orthographic) {
    OrthographicParams o;
    o.centerMm = p.centerMm;
    o.direction = forward;
    o.up = rolledUp;
    o.width = p.width;
    o.height = p.height;
    o.pixelMm = 2.0 * p.fitRadiusMm / double(std::max(1, std::min(p.width, p.height)));
    o.backMm = std::max(p.distanceMm, 2.0 * p.fitRadiusMm);
    auto cam = OrthographicCamera::create(o);
    if (!cam.ok()) return cam.error();
    return std::unique_ptr<Camera>(std::make_unique<OrthographicCamera>(std::move(cam).value()));
  }
  AF_TRY(checkRange(p.fovDeg, kFovDegRange, "fov_deg"));
  const double distance = p.distanceMm > 0.0 ? p.distanceMm : p.fitRadiusMm / std::sin(0.5 * degToRad(p.fovDeg));
  PinholeParams pin;
  pin.eyeMm = p.centerMm - distance * forward;
  pin.direction = forward;
  pin.up = rolledUp;
  pin.fovDeg = p.fovDeg;
  pin.width = p.width;
  pin.height = p.height;
  pin.nearMm = p.nearMm;
  auto cam = PinholeCamera::create(pin);
  if (!cam.ok()) return cam.error();
  return std::unique_ptr<Camera>(std::make_unique<PinholeCamera>(std::move(cam).value()));
}

}  // namespace af::geometry

#include "render/volume/mpr.h"

#include <algorithm>
#include <cmath>

#include "geometry/camera.h"

namespace af::render {

namespace {
struct Axes {
  Vec3 normal, up;
};
// (normal = viewing direction, up) giving the radiological image axes of mpr.h.
Axes standardAxes(MprOrientation o) {
  switch (o) {
    case MprOrientation::Axial: return {{0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}};     // from the feet, anterior up
    case MprOrientation::Coronal: return {{0.0, -1.0, 0.0}, {0.0, 0.0, 1.0}};  // from the front, superior up
    case MprOrientation::Sagittal: return {{1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};  // from the left, superior up
    case MprOrientation::Oblique: break;
  }
  return {{0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}};
}
// Rays start this many steps behind the plane, so one lattice point lies on it exactly.
constexpr int kStepsBehind = 4096;

// The orthographic camera of a view: centred on the cursor, looking along the normal.
geometry::OrthographicParams cameraParamsOf(const MprView& v, double backMm) {
  geometry::OrthographicParams o;
  o.centerMm = v.cursorMm;
  o.direction = v.normal;
  o.up = v.up;
  o.pixelMm = v.pixelMm;
  o.width = v.width;
  o.height = v.height;
  o.backMm = backMm;
  return o;
}
}  // namespace

Result<MprOrientation> mprOrientationFromName(const std::string& n) {
  if (n == "axial") return MprOrientation::Axial;
  if (n == "coronal") return MprOrientation::Coronal;
  if (n == "sagittal") return MprOrientation::Sagittal;
  if (n == "oblique") return MprOrientation::Oblique;
  return makeError(ErrorCode::InvalidArgument, "unknown plane '" + n + "' (axial, coronal, sagittal or oblique)");
}

const char* mprOrientationName(MprOrientation o) {
  switch (o) {
    case MprOrientation::Axial: return "axial";
    case MprOrientation::Coronal: return "coronal";
    case MprOrientation::Sagittal: return "sagittal";
    case MprOrientation::Oblique: return "oblique";
  }
  return "?";
}

Result<MprView> mprViewCovering(const Vec3& cursor, const Vec3& normal, const Vec3& up, const Volume& volume,
                                double pixelMm, int width, int height) {
  MprView v;
  v.cursorMm = cursor;
  v.normal = normal;
  v.up = up;
  const Vec3 spacing = volume.spacingMm();
  const double smallest = std::min({spacing.x, spacing.y, spacing.z});
  v.pixelMm = pixelMm > 0.0 ? pixelMm : smallest;
  Vec3 lo, hi;
  volume.worldBounds(lo, hi);
  const int cover = std::clamp(int(std::ceil(glm::length(hi - lo) / v.pixelMm)), 1, geometry::kMaxCameraPx);
  v.width = width > 0 ? width : cover;
  v.height = height > 0 ? height : cover;
  v.stepMm = 0.5 * smallest;
  AF_TRY(validateMprView(v));
  return v;
}

Result<MprView> standardMprView(MprOrientation o, const Vec3& cursor, const Volume& volume, double pixelMm, int width,
                                int height) {
  if (o == MprOrientation::Oblique)
    return makeError(ErrorCode::InvalidArgument, "an oblique plane needs its normal and up vector");
  const Axes axes = standardAxes(o);
  return mprViewCovering(cursor, axes.normal, axes.up, volume, pixelMm, width, height);
}

Status validateMprView(const MprView& v) {
  auto bad = [](const std::string& m) { return makeError(ErrorCode::InvalidArgument, "MPR: " + m); };
  if (!allFinite(v.cursorMm)) return bad("the cursor must be finite");
  AF_TRY(checkRange(v.thicknessMm, kMprSlabThicknessMmRange, "MPR: slab thickness"));
  AF_TRY(checkRange(v.stepMm, kRayStepMmRange, "MPR: slab step"));
  auto camera = geometry::OrthographicCamera::create(cameraParamsOf(v, 1.0));
  if (!camera.ok()) return camera.error().withContext("MPR");
  return {};
}

Vec2 mprPixelOf(const MprView& v, const Vec3& p) {
  const Vec3 f = glm::normalize(v.normal), r = glm::normalize(glm::cross(f, v.up)), u = glm::cross(r, f);
  const Vec3 d = p - v.cursorMm;
  return {0.5 * (v.width - 1) + glm::dot(d, r) / v.pixelMm, 0.5 * (v.height - 1) - glm::dot(d, u) / v.pixelMm};
}

Result<MprRenderSetup> mprRenderSetup(const Volume& volume, const MprView& v, double missValue) {
  AF_TRY(validateMprView(v));
  const bool thick = v.thicknessMm > 0.0;
  const double h = thick ? v.stepMm : 1.0;
  AF_ASSIGN(const geometry::OrthographicCamera camera, geometry::OrthographicCamera::create(cameraParamsOf(v, kStepsBehind * h)));
  MprRenderSetup out;
  out.camera = std::make_unique<geometry::OrthographicCamera>(camera);
  VolumeRenderSettings& s = out.settings;
  s.interpolation = v.interpolation;
  s.stepMm = h;
  s.missValue = missValue;
  const ValueRange range = volume.valueRange();
  s.windowLow = range.min;
  s.windowHigh = range.max > range.min ? range.max : range.min + 1.0;
  // The slab between two planes across the view, each half a step from the nearest lattice
  // point so float rounding cannot decide whether an end sample counts: a thin slab holds the
  // single lattice point on the plane, a thick one the 2M + 1 points c + m h, |m| <= M =
  // floor(thickness / 2h), symmetric about the plane.
  const Vec3 n = camera.forward();
  const double c = glm::dot(n, v.cursorMm);
  const double half = (thick ? std::floor(0.5 * v.thicknessMm / h + 1e-9) + 0.5 : 0.5) * h;
  s.clipPlanes = {{n, c + half}, {-n, -(c - half)}};
  s.mode = !thick || v.slab == ProjectionMode::Mean ? CompositeMode::XrayAverage
           : v.slab == ProjectionMode::Maximum      ? CompositeMode::Mip
                                                    : CompositeMode::MinIp;
  return out;
}

Result<MprImage> renderMpr(VolumeRenderer& renderer, const Volume& volume, const MprView& v, double missValue) {
  AF_ASSIGN(MprRenderSetup setup, mprRenderSetup(volume, v, missValue));
  AF_ASSIGN(VolumeFrame frame, renderer.renderImage(*setup.camera, setup.settings, v.width, v.height));

  MprImage out;
  out.values = Image(v.width, v.height, 1);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) out.values.at(x, y) = frame.rgba.at(x, y, 3);
  const geometry::RayGrid g = setup.camera->rayGrid();
  out.originMm = g.origin00 + (kStepsBehind * setup.settings.stepMm) * setup.camera->forward();
  out.duMm = g.originDi;
  out.dvMm = g.originDj;
  out.cursorPx = mprPixelOf(v, v.cursorMm);
  out.stats = frame.stats;
  return out;
}

}  // namespace af::render

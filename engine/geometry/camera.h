// The camera interface every renderer takes (DESIGN.md, "Cameras"): a pixel centre (i, j) of
// the camera's native W x H grid, (0, 0) the centre of the top-left pixel, i along a row, j down
// the rows, maps to a ray in world mm; clipFromWorld places rasterised layers in the same grid.
//
// Every camera here (C-arm pinhole, endoscopic pinhole, orthographic) has rays whose origin and
// direction are affine in (i, j), so one RayGrid describes all of them:
//   origin(i, j)    = origin00 + i originDi + j originDj
//   direction(i, j) = direction00 + i directionDi + j directionDj   (not unit length)
// A renderer sends the grid to the GPU as six vectors, and a render target of another size (a
// reduced-resolution frame, a tile, a zoomed region) is the same grid resampled (forTarget), so
// no renderer needs a second code path for it.
#pragma once

#include <memory>

#include "core/math.h"
#include "core/result.h"
#include "core/input_range.h"
#include "geometry/carm_geometry.h"

namespace af::geometry {

struct RayGrid {
  Vec3 origin00{0.0}, originDi{0.0}, originDj{0.0};
  Vec3 direction00{0.0, 0.0, 1.0}, directionDi{0.0}, directionDj{0.0};
  double nearMm = 0.0;  // rays start this far from their origin along their unit direction

  Vec3 origin(double i, double j) const { return origin00 + i * originDi + j * originDj; }
  Vec3 direction(double i, double j) const { return direction00 + i * directionDi + j * directionDj; }
  Ray ray(double i, double j) const;
};

// The pixel rectangle [x0, x0 + w] x [y0, y0 + h] of the native grid (pixel edges, so the full
// view is {0, 0, W, H}) covered by a target of targetW x targetH pixels: target pixel centre
// (a, b) sits at native position x0 - 1/2 + (a + 1/2) w / targetW (likewise in y).
struct PixelRegion {
  double x0 = 0.0, y0 = 0.0, width = 0.0, height = 0.0;
};
RayGrid resampleRayGrid(const RayGrid& native, const PixelRegion& region, int targetWidth, int targetHeight);

class Camera {
 public:
  virtual ~Camera() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual RayGrid rayGrid() const = 0;
  // Vulkan clip space (y down, depth 0..1 from nearMm to farMm along the view direction) of the
  // native pixel grid: framebuffer pixel (i, j) of a W x H target holds native pixel (i, j).
  virtual Mat4 clipFromWorld(double nearMm, double farMm) const = 0;
  // Unit direction of the central ray (slices for texture slicing are perpendicular to it).
  virtual Vec3 forward() const = 0;
  // The point rays start from: the eye or source, or for an orthographic camera the centre of
  // its image plane. Slices sit at depths measured from it along forward().
  virtual Vec3 viewPoint() const = 0;
  virtual bool orthographic() const { return false; }
  virtual std::unique_ptr<Camera> clone() const = 0;

  Ray pixelRay(const Vec2& pixel) const { return rayGrid().ray(pixel.x, pixel.y); }
  // The grid of a target of any size covering the whole view.
  RayGrid rayGridForTarget(int targetWidth, int targetHeight) const {
    return resampleRayGrid(rayGrid(), {0.0, 0.0, double(width()), double(height())}, targetWidth, targetHeight);
  }
};

// The C-arm: rays from the source through the detector pixel centres (calibration included).
class CarmCamera final : public Camera {
 public:
  explicit CarmCamera(const CarmGeometry& geometry) : g_(geometry) {}
  int width() const override { return g_.widthPx; }
  int height() const override { return g_.heightPx; }
  RayGrid rayGrid() const override;
  Mat4 clipFromWorld(double nearMm, double farMm) const override;
  Vec3 forward() const override { return -g_.detectorNormalWorld; }
  Vec3 viewPoint() const override { return g_.sourceWorld; }
  std::unique_ptr<Camera> clone() const override { return std::make_unique<CarmCamera>(*this); }
  const CarmGeometry& geometry() const { return g_; }

 private:
  CarmGeometry g_;
};

// Valid ranges (docs/INPUT_RANGES.md), checked where the parameters are parsed (options, scene
// files) and again by create().
inline constexpr InputRange kCameraPxRange{1.0, 16384.0, "px",
                                           "the 2-D image limit Vulkan devices guarantee (maxImageDimension2D)", true};
inline constexpr InputRange kFovDegRange{0.1, 170.0, "deg", "a pinhole view: 180 deg has no image plane"};
// The near plane of the endoscopic camera as a user gives it (`endoscope`, `fly --near-mm`);
// create() takes [0, 1e6) mm.
inline constexpr InputRange kNearMmRange{0.0, 1e5, "mm", "rays start this far from the eye; 100 m is beyond any volume"};
inline constexpr int kMaxCameraPx = int(kCameraPxRange.max);
inline constexpr double kMinFovDeg = kFovDegRange.min, kMaxFovDeg = kFovDegRange.max;

struct PinholeParams {
  Vec3 eyeMm{0.0};
  Vec3 direction{0.0, 1.0, 0.0};
  Vec3 up{0.0, 0.0, 1.0};
  double fovDeg = 30.0;   // spans the H rows edge to edge
  int width = 512, height = 512;
  double nearMm = 0.5;
  // Horizontal shift of the principal point in pixels (0: the image centre): an off-axis view,
  // as each eye of a stereo pair (angioscopy/stereo.h) needs. |shift| <= 4 W.
  double shiftPx = 0.0;
};

// The endoscopic camera of DESIGN.md: f = D/|D|, r = normalize(f x U), u = r x f,
// s = 2 tan(F/2) / H, direction(i, j) = f + (i - (W-1)/2 - shiftPx) s r - (j - (H-1)/2) s u.
class PinholeCamera final : public Camera {
 public:
  static Result<PinholeCamera> create(const PinholeParams& params);
  int width() const override { return p_.width; }
  int height() const override { return p_.height; }
  RayGrid rayGrid() const override;
  Mat4 clipFromWorld(double nearMm, double farMm) const override;
  Vec3 forward() const override { return f_; }
  Vec3 viewPoint() const override { return p_.eyeMm; }
  std::unique_ptr<Camera> clone() const override { return std::make_unique<PinholeCamera>(*this); }
  const PinholeParams& params() const { return p_; }
  Vec3 right() const { return r_; }
  Vec3 upVector() const { return u_; }
  double pixelSlope() const { return s_; }  // tangent per pixel at the image centre

 private:
  PinholeParams p_;
  Vec3 f_, r_, u_;
  double s_ = 0.0;
};

struct OrthographicParams {
  Vec3 centerMm{0.0};   // image centre on the image plane, rays start here (minus backMm)
  Vec3 direction{0.0, 1.0, 0.0};
  Vec3 up{0.0, 0.0, 1.0};
  double pixelMm = 0.5;
  int width = 512, height = 512;
  // Rays start this far behind the centre, so a plane through the middle of a volume still
  // sees all of it; the renderers clip to the volume anyway.
  double backMm = 1e4;
};

// Parallel rays along f through the pixel grid: origin(i, j) = c - backMm f + (i - (W-1)/2) p r
// - (j - (H-1)/2) p u.
class OrthographicCamera final : public Camera {
 public:
  static Result<OrthographicCamera> create(const OrthographicParams& params);
  int width() const override { return p_.width; }
  int height() const override { return p_.height; }
  RayGrid rayGrid() const override;
  Mat4 clipFromWorld(double nearMm, double farMm) const override;
  Vec3 forward() const override { return f_; }
  Vec3 viewPoint() const override { return p_.centerMm - p_.backMm * f_; }
  bool orthographic() const override { return true; }
  std::unique_ptr<Camera> clone() const override { return std::make_unique<OrthographicCamera>(*this); }
  const OrthographicParams& params() const { return p_; }
  Vec3 right() const { return r_; }
  Vec3 upVector() const { return u_; }

 private:
  OrthographicParams p_;
  Vec3 f_, r_, u_;
};

// The orbit camera: on a sphere about a centre, looking at it. Azimuth 0, elevation 0 is the
// anterior view in the radiological convention: the eye at centre + distance * y looking along
// -y, up +z, so the patient's right is on the image's left (as on the C-arm's AP image and the
// coronal MPR). Azimuth turns the eye about +z (90: from the patient's left side, looking along
// +x); elevation raises it towards +z (looking down); roll turns the image about the view
// direction. distanceMm <= 0 picks the distance at which a sphere of fitRadiusMm fills the field
// of view (radius / sin(fov/2)); the orthographic version sizes its pixels so the sphere's
// diameter spans the shorter image side.
struct OrbitParams {
  Vec3 centerMm{0.0};
  double azimuthDeg = 0.0, elevationDeg = 0.0, rollDeg = 0.0;
  double distanceMm = 0.0;
  double fitRadiusMm = 100.0;
  double fovDeg = 30.0;
  bool orthographic = false;
  int width = 512, height = 512;
  double nearMm = 0.5;
};
// Valid orbit ranges (docs/INPUT_RANGES.md): the `vr` options and the scene's camera.orbit keys.
inline constexpr InputRange kOrbitTurnDegRange{-360.0, 360.0, "deg", "azimuth and roll: a full turn either way"};
inline constexpr InputRange kOrbitElevationDegRange{-89.9, 89.9, "deg", "at +-90 the view direction is parallel to up (+z)"};
inline constexpr InputRange kOrbitDistanceMmRange{0.0, 1e6, "mm", "0: the volume fills the view; 1 km is far beyond any volume"};
// Refuses out-of-range parameters, naming them by their scene keys (azimuth_deg, ...).
Result<std::unique_ptr<Camera>> makeOrbitCamera(const OrbitParams& params);

}  // namespace af::geometry

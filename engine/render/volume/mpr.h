// Multiplanar reformation (seed 001, 13.2.1): a plane through the volume at any orientation,
// sampled on a pixel grid of known mm spacing, and thick-slab MPR (the maximum, minimum or mean
// over a thickness across the plane). It is the ray caster with an orthographic camera along the
// plane's normal, clipped to the slab: no second sampler exists for it.
//
// Standard planes in the radiological convention, centred on a cursor (world mm) they share:
//   axial     seen from the feet: image right = patient left (-x), image down = posterior (-y)
//   coronal   seen from the front: image right = patient left (-x), image down = inferior (-z)
//   sagittal  seen from the patient's left: image right = posterior (-y), down = inferior (-z)
//   oblique   any normal (the viewing direction) and up vector
// Pixel (i, j) of a W x H image lies at cursor + (i - (W-1)/2) pixelMm r - (j - (H-1)/2) pixelMm u
// with r = normalize(normal x up), u = r x normal (geometry/camera.h, the orthographic camera).
#pragma once

#include <memory>
#include <string>

#include "core/image.h"
#include "core/input_range.h"
#include "core/parallel_projection.h"
#include "core/volume.h"
#include "geometry/camera.h"
#include "render/volume/render_settings.h"
#include "render/volume/volume_renderer.h"

namespace af::render {

enum class MprOrientation { Axial, Coronal, Sagittal, Oblique };
Result<MprOrientation> mprOrientationFromName(const std::string& name);
const char* mprOrientationName(MprOrientation orientation);

// The ranges of what a user gives (docs/INPUT_RANGES.md; `mpr --pixel-mm`, `--thickness-mm`;
// `--step-mm`, the thick slab's sample spacing, is a ray step: kRayStepMmRange).
inline constexpr InputRange kMprPixelMmRange{1e-3, 100.0, "mm",
                                             "a micrometre is finer than any voxel; at 100 mm a 16384 px image "
                                             "spans over a kilometre"};
inline constexpr InputRange kMprSlabThicknessMmRange{0.0, 1000.0, "mm", "0: the plane itself; a metre holds a whole body"};

struct MprView {
  Vec3 cursorMm{0.0};
  Vec3 normal{0.0, 0.0, 1.0};  // viewing direction across the plane
  Vec3 up{0.0, 1.0, 0.0};
  double pixelMm = 0.5;
  int width = 256, height = 256;
  double thicknessMm = 0.0;    // 0: the plane itself; > 0: a slab, sampled at the 2M + 1 points
                               // cursor-plane + m stepMm, |m| <= thickness / (2 stepMm)
  ProjectionMode slab = ProjectionMode::Maximum;
  double stepMm = 0.25;        // sample spacing across a thick slab
  Interpolation interpolation = Interpolation::Linear;
};

// A plane through the cursor (viewing direction normal, image up) covering the volume: pixel
// size its smallest voxel spacing (unless pixelMm > 0), size its bounding sphere's diameter
// (unless width/height > 0), thick-slab step half the smallest spacing.
Result<MprView> mprViewCovering(const Vec3& cursorMm, const Vec3& normal, const Vec3& up, const Volume& volume,
                                double pixelMm = 0.0, int width = 0, int height = 0);
// The same for a standard plane, with its radiological axes.
Result<MprView> standardMprView(MprOrientation orientation, const Vec3& cursorMm, const Volume& volume,
                                double pixelMm = 0.0, int width = 0, int height = 0);
Status validateMprView(const MprView& view);

struct MprImage {
  Image values;          // physical values, 1 channel; outside the volume: missValue
  Vec3 originMm{0.0};    // world centre of pixel (0, 0) on the plane
  Vec3 duMm{0.0}, dvMm{0.0};  // world step to the next pixel along a row / down a column
  Vec2 cursorPx{0.0};    // where the cursor lies in the image
  VolumeRenderStats stats;
};

// world point -> (i, j) on the view's pixel grid (the component across the plane is dropped).
Vec2 mprPixelOf(const MprView& view, const Vec3& worldMm);

// The orthographic camera and the ray-caster settings that render the view: the physical value
// in the alpha channel, and in rgb the grey of the window [settings.windowLow, windowHigh] (the
// volume's range unless the caller changes it). renderMpr renders them and reads the value
// back; the viewer renders them into a target that stays on the GPU.
struct MprRenderSetup {
  std::unique_ptr<geometry::OrthographicCamera> camera;
  VolumeRenderSettings settings;
};
Result<MprRenderSetup> mprRenderSetup(const Volume& volume, const MprView& view, double missValue = 0.0);

Result<MprImage> renderMpr(VolumeRenderer& renderer, const Volume& volume, const MprView& view, double missValue = 0.0);

}  // namespace af::render

// Small synthetic volumes and cameras shared by the volume-renderer GPU tests.
#pragma once

#include "core/volume.h"
#include "geometry/camera.h"
#include "render/volume/render_settings.h"

namespace af::test {

// Tubes and a blob of bright "contrast" on a dark, slightly noisy background in an oblique,
// anisotropic grid (spacing 0.8 x 0.9 x 1.1 mm), int16 with a rescale: exercises the world,
// voxel and texture mappings, the rescale and the empty-space grid (most bricks are empty).
Volume makeVesselVolume(int n = 48);
// A field linear in world coordinates: value = dot(gradient, x) + offset (float voxels).
Volume makeLinearVolume(const Vec3& gradientPerMm, double offset, int n = 24);

// An orbit camera that fits the volume.
std::unique_ptr<geometry::Camera> orbitCamera(const Volume& volume, double azimuthDeg, double elevationDeg, int width,
                                              int height, bool orthographic = false);

// DVR settings for makeVesselVolume: transparent background, opaque lumen.
render::VolumeRenderSettings vesselDvrSettings();
// 2-D widgets for makeVesselVolume (gradients up to about 300 per mm at the walls): Levoy's
// triangle on the wall value 200, and a box on the lumen's low-gradient core.
render::TransferWidgets vesselWidgets();

// Angioscopy: an endoscopic camera inside the straight tube of makeVesselVolume, a quarter of the
// way along it, looking along its axis (fov 90 degrees), and settings that make the bright lumen
// transparent and the darker wall opaque (physical 0 .. 400), depth-shaded.
std::unique_ptr<geometry::Camera> angioscopyCamera(const Volume& volume, int width, int height);
render::VolumeRenderSettings angioscopySettings();

double maxAbsDifference(const Image& a, const Image& b, int channels = 4);
// The mean of channel 3 (opacity) over the image.
double meanAlpha(const Image& rgba);
// A 1-D transfer function transparent over [low, high]: with widgets, the 2-D part alone.
render::TransferFunction transparentTf(double low, double high);

}  // namespace af::test

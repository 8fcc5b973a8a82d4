// A small fused scene for the GPU fusion tests: a C-arm looking at a sphere mesh (the "vessel")
// inside a ball of soft tissue with a denser core, and a CPU rasterizer of the mesh for the
// reference images.
#pragma once

#include <vector>

#include "core/image.h"
#include "core/mesh.h"
#include "core/volume.h"
#include "geometry/carm_geometry.h"

namespace af::test {

geometry::CarmGeometry smallCarm(double primaryDeg, double secondaryDeg, int pixels = 96);
// UV sphere, outward normals, counter-clockwise from outside.
Mesh sphereMesh(const Vec3& centerMm, double radiusMm, int rings = 24, int segments = 48);
// int16 HU volume: air, a 32 mm ball of 40 HU, a 12 mm core of 80 HU at centerMm, 2 mm voxels.
Volume tissueBall(const Vec3& centerMm = {0, 0, 0}, double spacingMm = 2.0);
// Per-pixel depth (distance from the source along the central ray) of the nearest triangle
// covering the pixel centre, +inf elsewhere.
std::vector<double> rasterizeMeshDepth(const geometry::CarmGeometry& g, const Mesh& mesh);
// int16 HU volume on an oblique, anisotropic 48 x 44 x 26 grid (0.9 x 0.8 x 1.3 mm, turned and
// offset from the origin, then translated by offsetMm): a bone shell around soft tissue with a
// sinusoidal texture, in air. The DRR tests' volume, at the origin and far from it.
Volume obliqueShellVolume(const Vec3& offsetMm = Vec3(0.0));
// Flat-ish fluoroscopy test frame with structure (gradients and a bright disc), values in [0, 1].
Image testFluoroFrame(int width, int height, int frameIndex);

}  // namespace af::test

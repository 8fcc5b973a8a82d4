// CPU reference (double precision) of the slab compositing of the fusion pass: the same
// view-aligned slice planes, classification (trilinear sample, table lookup, alpha =
// 1 - exp(-tau ds)) and back-to-front over operator as shaders/render/slice.frag and the
// fixed-function blend, evaluated per pixel along the ray through the pixel centre.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "core/image.h"
#include "core/volume.h"

namespace af {

struct SlabReferenceInput {
  const Volume* volume = nullptr;   // moving (CT/MR) world
  Mat4 movingFromFixed{1.0};
  // Planes n . x <= d (fixed world) bounding the slab and the grid; depths of the drawn slices
  // along centralRay from the source, back to front.
  std::vector<std::pair<Vec3, double>> halfSpaces;
  std::vector<double> sliceDepthsMm;
  Vec3 sourceMm, centralRay;
  double sliceSpacingMm = 0.5;
  // (r, g, b, tau) at a physical value (point classification).
  std::function<std::array<double, 4>(double)> classify;
  // Pre-integrated classification instead, when set: premultiplied (r, g, b, alpha) of the
  // segment from the front value to the back value (sampled ds further along the ray).
  std::function<std::array<double, 4>(double front, double back, double dsMm)> classifySegment;
  // World point of pixel (x, y) on the detector.
  std::function<Vec3(int, int)> pixelWorld;
  int width = 0, height = 0;
};

// Composites onto `layer` (4 channels, premultiplied, the mesh colour already there) where the
// sample lies in front of meshDepthMm (distance from the source along the central ray; +inf
// without mesh). Returns the per-pixel count of samples that contributed (alpha > 0).
std::vector<int> referenceSlabComposite(const SlabReferenceInput& in, const std::vector<double>& meshDepthMm,
                                        Image& layer);

}  // namespace af

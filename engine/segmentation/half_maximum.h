// The vessel wall at the half-maximum: the surface goes through the 50 % level between the
// lumen and its *local* background (the full-width-at-half-maximum criterion of vessel sizing),
// not through the hysteresis threshold that selects which voxels are vessel.
//
// Why local: beside bone or dense soft tissue the background is higher than in air, so a
// global iso-value puts the wall too far out there and too far in elsewhere. The background is
// estimated per block of blockVoxels^3 voxels as the median of the voxels (every other one
// along each axis) below a cutoff (the pipeline's: a quarter of the contrast, or the end of a
// bone class; a block's partial-volume edge voxels are a small minority and barely move a
// median), blocks with too few such voxels take the mean of their
// valid neighbours (repeatedly, then the global background), and the value at a voxel is the
// trilinear interpolation of the block centres. The field
//     f(x) = (v(x) - b(x)) / (lumen - b(x))
// is 0 in the background, 1 in a fully opacified lumen and 0.5 at the wall; the mesh is its
// iso-surface at 0.5 and the vessel analysis measures diameters on the same field, so the two
// agree by construction. Deterministic: blocks and slices are independent work items.
#pragma once

#include <vector>

#include "core/volume.h"

namespace af::seg {

struct HalfMaximumOptions {
  int blockVoxels = 16;
  double minValidFraction = 0.1;  // a block needs this share of non-vessel voxels for its own median
  int threads = 0;
};

struct LocalBackground {
  Dims3 blocks;
  int blockVoxels = 16;
  std::vector<float> values;  // per block, physical units
  // Trilinear between block centres, clamped at the edges; voxel coordinates.
  double at(double i, double j, double k) const;
};

// Errors: empty volume, non-finite values, lumenValue not above globalBackground.
Result<LocalBackground> estimateLocalBackground(const Volume& volume, double lower, double globalBackground,
                                                const HalfMaximumOptions& options = {});

// The normalised contrast field above (Float32, the volume's grid and placement).
Result<Volume> halfMaximumField(const Volume& volume, const LocalBackground& background, double lumenValue,
                                int threads = 0);

// Whether every block's background lies within `tolerance` (physical units) of `value`: the
// field is then an affine map of the volume, f = (v - value) / (lumen - value), and
// uniformHalfMaximumField gives it as the volume's own voxels with that rescale (a copy of the
// bytes, a quarter of a float field's memory for uint8 data, and the same surface: marching
// cubes interpolates the same values).
bool backgroundIsUniform(const LocalBackground& background, double value, double tolerance);
Result<Volume> uniformHalfMaximumField(const Volume& volume, double background, double lumenValue);

constexpr double kHalfMaximumLevel = 0.5;

// The labels grown by one voxel (3x3x3 cube), the mask of the half-maximum mesh: when the
// selection threshold lies above the wall level (a bone guard, or the 70 % that partial-volume
// edges once caused), the wall voxels just outside the labels must still take part in the
// interpolation, or the mesh snaps to edge mid-points inside the true wall.
Result<Volume> dilateLabels(const Volume& labels, int threads = 0);

}  // namespace af::seg

// Where a volume carries information: the foreground masks that decide which voxels the metric
// samples (issue 15). A vessel-only volume (a 3DRA, or an MR angiogram whose background was
// masked to zero) is about 1 % vessels and 99 % one value; sampled everywhere, MI is decided by
// that background against whatever the other volume shows there, and poses that are not the
// truth score higher. Sampling the vessels and a margin of the anatomy around them makes the
// histogram say how the two images agree where one of them shows something.
//
// Masks are float volumes on the image's grid, 1 where samples are taken and 0 elsewhere; the
// registration pyramid averages them like the images (registration/pyramid.h), so a coarse
// voxel is in the mask when any of its fine voxels is (value > 0).
#pragma once

#include <string>

#include "core/volume.h"

namespace af::registration {

struct ForegroundMaskReport {
  bool applied = false;           // false: the volume is not mostly one value, sample everywhere
  double backgroundValue = 0.0;   // the value that fills most of the grid (physical units)
  double backgroundFraction = 0.0;
  double foregroundFraction = 0.0;  // of the grid, before the margin
  double maskFraction = 0.0;        // of the grid, with the margin (1 when not applied)
  double marginMm = 0.0;
};

// The automatic mask: when one value fills more than kMostlyOneValueFraction of the grid, the
// voxels that differ from it by more than 1 % of the range, grown by marginMm (a box of that
// half-width in mm per axis). Volumes that are not mostly one value (a head with noisy air, a
// CT) get no mask: the report says applied = false and the returned mask is empty.
constexpr double kMostlyOneValueFraction = 0.5;
constexpr double kDefaultMaskMarginMm = 4.0;
Volume automaticForegroundMask(const Volume& volume, ForegroundMaskReport* report = nullptr,
                               double marginMm = kDefaultMaskMarginMm);

// A mask file for `image`: the same grid (dims and worldFromVoxel within 1e-4 mm) and at least
// one non-zero voxel. Returns it as a 0/1 float mask; messages name maskName and imageName.
Result<Volume> maskForImage(const Volume& mask, const Volume& image, const std::string& maskName,
                            const std::string& imageName);

// Voxels of `mask` that are non-zero.
int64_t maskVoxelCount(const Volume& mask);

}  // namespace af::registration

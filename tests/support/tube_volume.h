// Analytic vessels for the angioscopy tests: a straight tube of radius R along the world x axis
// through the origin, the lumen at `contrast` on a background of 0, its edge blurred by a
// Gaussian point spread of sigma mm (value(r) = contrast Phi((R - r) / sigma), the exact profile
// of a blurred half-space, accurate for R >> sigma). Float voxels, isotropic spacing.
#pragma once

#include "core/volume.h"

namespace af::test {

struct TubeSpec {
  double radiusMm = 2.5;
  double sigmaMm = 0.25;
  double contrast = 400.0;
  double spacingMm = 0.5;
  double lengthMm = 40.0;  // along x, centred on the origin
  double marginMm = 4.0;   // beyond the radius on y and z
};
Volume makeTubeVolume(const TubeSpec& spec);

}  // namespace af::test

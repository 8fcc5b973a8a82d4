// Perspective (cone-beam) projection from a point source onto a flat detector, and the CPU
// reference of the X-ray line integral (digitally reconstructed radiograph) in double.
// The GPU kernel (shaders/render/drr.comp) uses the same sample positions: along the segment
// where the ray from the source to a pixel centre crosses the grid's outer faces, N = ceil(L /
// step) equal sub-intervals are sampled at their midpoints (midpoint rule, error O(step^2)).
#pragma once

#include "core/image.h"
#include "core/input_range.h"
#include "core/volume.h"

namespace af {

struct PerspectiveProjection {
  int width = 0, height = 0;
  Vec3 sourceMm;          // X-ray focal spot in world mm
  Vec3 pixelOriginMm;     // world centre of detector pixel (0, 0)
  Vec3 duMm, dvMm;        // world step to the next pixel along a row / down a column
  double stepMm = 0.5;    // nominal sample spacing along each ray
};

// Linear attenuation from the volume's physical value: mu = max(0, muPerValue * v + muOffset)
// in 1/mm. For CT in HU with water at muWater: muPerValue = muWater / 1000, muOffset = muWater.
struct AttenuationMap {
  double muPerValue = 0.0193 / 1000.0;
  double muOffset = 0.0193;
  static AttenuationMap fromHounsfield(double muWaterPerMm = 0.0193) {
    return {muWaterPerMm / 1000.0, muWaterPerMm};
  }
};

// Valid ranges of the DRR inputs (docs/INPUT_RANGES.md): `drr`, `fluoro` and the scene check these.
inline constexpr InputRange kDrrStepMmRange{0.01, 100.0, "mm",
                                            "finer than any voxel; a ray of 1 m at 0.01 mm is 1e5 samples"};
inline constexpr InputRange kMuWaterPerMmRange{1e-4, 1.0, "1/mm", "water is about 0.02/mm at diagnostic energies"};

// Source, detector and its extent within this distance of the origin (see the .cpp for why).
constexpr double kMaxProjectionDistanceMm = 1e7;
Status validatePerspectiveProjection(const PerspectiveProjection& projection);

// Line integral of mu (dimensionless optical depth) per pixel: the DRR before exp().
Image referenceLineIntegrals(const Volume& volume, const PerspectiveProjection& projection,
                             const AttenuationMap& attenuation);

}  // namespace af

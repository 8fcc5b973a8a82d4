// Parallel (orthographic) projection of a volume along a direction, and its CPU reference
// ray caster in double precision. The GPU kernels (shaders/render/project.comp) use the same
// setup and the same sample positions, so their output is compared sample set for sample set.
#pragma once

#include "core/image.h"
#include "core/volume.h"

namespace af {

enum class ProjectionMode : int { Maximum = 0, Minimum = 1, Mean = 2 };

struct ParallelProjection {
  int width = 0, height = 0;
  Vec3 originMm;     // world centre of pixel (0, 0) on the entry plane
  Vec3 duMm, dvMm;   // world step from one pixel to the next along a row / down a column
  Vec3 stepMm;       // world step between samples along the ray (unit direction * step length)
  double missValue;  // written where a ray meets no sample (outside the volume)
};

// A view of the whole volume: the image plane is perpendicular to viewDirection, centred on the
// volume centre, and covers the bounding sphere of the grid. upHint picks the image's up
// direction (it is made perpendicular; a hint parallel to the view falls back to +y or +z).
Result<ParallelProjection> makeParallelProjection(const Volume& volume, const Vec3& viewDirection,
                                                  const Vec3& upHint, int width, int height,
                                                  double stepMm);

// Range of sample indices k (sample at originMm + x du + y dv + k stepMm) whose position lies in
// the grid's outer faces, in voxel coordinates: returns false when the ray misses the grid.
bool sampleRange(const Dims3& dims, const Vec3& originVoxel, const Vec3& stepVoxel, int64_t& kFirst,
                 int64_t& kLast);

// CPU reference (double precision, trilinear, clamp to edge) of the maximum, minimum or mean
// along each ray. Runs on all hardware threads; the result does not depend on their number.
Image referenceProjection(const Volume& volume, const ParallelProjection& projection,
                          ProjectionMode mode);

}  // namespace af

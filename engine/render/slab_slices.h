// The slab proxy geometry: view-aligned planes (perpendicular to the C-arm's central ray) at a
// fixed spacing, each clipped to the convex region slab ∩ soft-tissue volume, ordered back to
// front (farthest from the source first), as a triangle list in fixed-world mm.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "core/math.h"
#include "core/result.h"
#include "core/input_range.h"
#include "core/volume.h"

namespace af::render {

struct Slab {
  Vec3 centerMm{0.0};       // fixed (3DRA) world
  Vec3 normal{0.0, 1.0, 0.0};  // unit, perpendicular to the slab faces
  double thicknessMm = 20.0;
};
// docs/INPUT_RANGES.md: the scene's slab.thickness_mm.
inline constexpr InputRange kSlabThicknessMmRange{0.01, 1000.0, "mm", "thinner than any voxel up to a whole body"};
// The scene's samples_per_voxel and the trace's --moving-samples-per-voxel.
inline constexpr InputRange kSlabSamplesPerVoxelRange{0.25, 16.0, "",
                                                      "slices per voxel: below 1/4 the slab aliases, above 16 only costs time"};
Status validateSlab(const Slab& slab);

// Half-space n . x <= d.
struct HalfSpace {
  Vec3 normal;
  double offset;
};

// The six faces of a voxel grid (its outer faces) placed in the fixed world by fixedFromVoxel.
std::vector<HalfSpace> gridHalfSpaces(const Dims3& dims, const Mat4& fixedFromVoxel);
std::vector<HalfSpace> slabHalfSpaces(const Slab& slab);

struct SliceGeometry {
  std::vector<glm::vec3> trianglesMm;  // 3 vertices per triangle, back-to-front slice order
  std::vector<double> sliceDepthsMm;   // depth (from the source along the central ray) per drawn slice
  int candidateSlices = 0;             // planes inside the region's depth range
  int culledSlices = 0;                // of which skipped as empty or fully transparent
};

// depthRangeMm: slices outside [lo, hi] are culled (empty-space skipping); pass the region's
// full range to draw all. Slices sit at depths k * spacing (k integer) from the source, so the
// set is stable while the slab moves (no shimmering).
SliceGeometry buildSlabSlices(const std::vector<HalfSpace>& region, const Vec3& sourceMm, const Vec3& centralRay,
                              double spacingMm, double depthMinMm, double depthMaxMm);
// The same at any depths (given far to near): the adaptive lattice of texture slicing.
SliceGeometry buildSlicesAtDepths(const std::vector<HalfSpace>& region, const Vec3& sourceMm, const Vec3& centralRay,
                                  const std::vector<double>& depthsFarToNearMm);

// Clips a convex polygon (in a plane) by a half-space (Sutherland-Hodgman).
std::vector<Vec3> clipPolygon(const std::vector<Vec3>& polygon, const HalfSpace& h);

// Per-brick physical value ranges: the fused view's slab clips and culls its slices to the bricks
// its transfer function can see. Built from the volume renderers' empty-space grid on the GPU
// (render/volume/empty_space_grid.h, EmptySpaceGrid::buildRanges).
struct BrickRange {
  std::vector<float> minValue, maxValue;  // physical, per brick
  Dims3 bricks;
  int brickSize = 8;
};

}  // namespace af::render

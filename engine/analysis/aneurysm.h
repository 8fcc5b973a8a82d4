// Saccular aneurysm measures: dome height and width, neck width, aspect ratio, volume.
//
// Finding one on the tree: a sac of at least minSacRadiusMm and either a terminal segment (one end a tree end, the other a branch point)
// whose largest lumen radius is at least minRadiusRatio times the median radius of the other
// segments at its branch point, and no longer than maxLengthRadii of its own largest radii (a
// sac, not a thick vessel). Given a seed point instead, the terminal segment nearest to it
// (or none: the sac is then what lies outside every segment's tube).
//
// The sac: the parent vessel is the union of balls around the points of every other segment,
// each of its segment's median radius (the median is not pulled up by the rays that cross the
// sac). The sac is the region of vessel voxels outside those balls connected (6-neighbours) to
// the sac's deepest point, inside a box of boxRadii largest radii; reaching the box's edge means
// a vessel, not a sac, and the candidate is dropped. The neck: the faces between sac voxels and
// parent-tube vessel voxels (their mid-points); the neck plane is their least-squares plane,
// its normal towards the sac; neck width is the largest distance between neck points. The
// dome: the wall (0.5 crossing of the half-maximum field) along rays from the sac's centroid,
// kept where the ray does not run into the parent tube and the point lies beyond the neck
// plane; dome height is the largest distance of those from the neck plane, dome width the
// largest distance between them projected on the plane (the widest diameter parallel to the
// neck). Volume: the sac voxels at or above the wall level beyond the neck plane. Aspect ratio:
// dome height / neck width. All measures are at voxel resolution or better (the neck points
// are voxel faces, half a voxel apart).
#pragma once

#include <optional>
#include <vector>

#include "analysis/centreline_graph.h"
#include "analysis/cross_section.h"
#include "core/result.h"
#include "core/volume.h"

namespace af::analysis {

struct AneurysmOptions {
  // 1.4: the 3DRA phantom's sidewall sac (ratio 1.43) is found, and at 1.3 a false one
  // appears there too (tests/unit/analysis/test_centrelines.cpp).
  double minRadiusRatio = 1.4;
  double minSacRadiusMm = 1.0;  // a dome under 2 mm across is not measured as an aneurysm (an infundibulum)
  double maxLengthRadii = 4.0;
  double boxRadii = 3.0;
  int domeRays = 200;
  int threads = 0;  // candidates are measured in parallel; the result does not depend on it
};

struct AneurysmMeasures {
  int segment = -1;                 // the sac's terminal segment, -1 when found from a seed alone
  Vec3 neckCentreMm{0.0}, neckNormal{0.0};
  double domeHeightMm = 0.0, domeWidthMm = 0.0, neckWidthMm = 0.0, aspectRatio = 0.0, volumeMm3 = 0.0;
  int64_t sacVoxels = 0;
};

// labels: uint8 vessel labels; field: the half-maximum field on the same grid (any voxel type).
std::vector<AneurysmMeasures> findAneurysms(const CentrelineGraph& graph, const Volume& labels, const Volume& field,
                                            const AneurysmOptions& options = {});

// The aneurysm at a seed point (world mm). Errors: the seed outside the grid, not in a vessel,
// or inside the parent vessel's tube; a sac that reaches the search box's edge.
Result<AneurysmMeasures> measureAneurysmAt(const CentrelineGraph& graph, const Volume& labels, const Volume& field,
                                           const Vec3& seedMm, const AneurysmOptions& options = {});

}  // namespace af::analysis

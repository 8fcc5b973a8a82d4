// Centreline extraction from the vessel label map: TEASAR (Sato et al. 2000), the tree-structure
// skeletoniser that the connectomics pipelines (Kimimaro) use on blobby neurons, because it is
// robust to exactly what a vessel tree carries: aneurysm sacs and nidus tangles.
//
// Per 26-connected vessel piece:
//  1. distance to the background (exact EDT, distance_transform.h);
//  2. root: the voxel geodesically farthest from the piece's first voxel (a tree end);
//  3. a shortest-path tree from the root whose step cost is length / dt^2, so paths keep to
//     the middle of the lumen at every calibre (cost grows 4x for half the distance);
//  4. repeatedly, the remaining voxel geodesically farthest from the root (breadth-first hop
//     count) is traced back along that tree to the skeleton built so far, and every voxel within
//     invalidationScale * dt + invalidationMm of the new path is removed from the candidates:
//     a blob is swallowed by the balls of the one path that enters it instead of sprouting a
//     spur per bump. A path shorter than the junction's dt + minBranchVoxels voxels is a spur of
//     the wall and is dropped (its voxels still removed);
//  5. the rescue of hidden branches: a thin vessel that runs within a few voxels of another
//     (wall to wall 1-1.5 voxels, or closing a loop with one it touches) lies inside that one's
//     balls, whose 2 dt + 1 voxel reach past its lumen, and gets no path of its own. So the
//     voxels farther than dt + 1 voxel from every skeleton point (outside its lumen and a
//     voxel's margin: its near zone) are candidates, farthest from the root first; each is
//     traced back to the skeleton along the same tree and kept when the path is no spur (as in
//     4) and at least minBranchVoxels of its own voxels (those outside every near zone) see
//     their nearest skeleton voxel, one less than 2 voxels deep, across the background on the
//     straight line between them: a vessel beside the traced one, not a bulge of its lumen (the
//     line from a bulge to the axis stays inside). A kept path is cut at its first voxel in a
//     near zone that sees its nearest skeleton voxel through the lumen and joined to it by the
//     straight line between them (in a wide lumen the tree's chains meet the skeleton late and
//     the path would run on beside the traced centreline); it joins the skeleton with a branch
//     point and its near zone is marked; a rejected one's own voxels mark theirs, so that each
//     candidate region is tried once. A loop-closing vessel is joined at one end (the graph
//     stays a tree; its other end is an end point beside the vessel it touches);
//  6. the union of the paths is a tree; nodes where its degree is not 2, segments the chains
//     in between, numbered in breadth-first order from the root.
// Ties are broken by voxel index everywhere; pieces are traced on several threads, each into
// its own graph, joined in the order the pieces were found: the graph is identical for any
// thread count. Radii are the EDT at each point (the
// caller replaces them with measured ones). Points are voxel centres; cross_section.h re-centres
// them on the measured lumen.
#pragma once

#include <cstdint>

#include "analysis/centreline_graph.h"
#include "core/result.h"
#include "core/volume.h"

namespace af::analysis {

struct CentrelineOptions {
  double invalidationScale = 2.0;
  double invalidationMm = 0.0;     // 0: one voxel (the smallest spacing)
  int minBranchVoxels = 2;         // a branch's length beyond its junction's dt; the rescue's voxels beside the skeleton
  int64_t minComponentVoxels = 30; // smaller pieces get no centreline
  bool rescueHidden = true;        // step 5; false: TEASAR alone
  int threads = 0;
};

// labels: uint8 on the volume grid (non-zero = vessel), with its worldFromVoxel.
// Errors: not a uint8 volume, empty volume. No vessel voxel gives an empty graph.
Result<CentrelineGraph> extractCentrelines(const Volume& labels, const CentrelineOptions& options = {});

}  // namespace af::analysis

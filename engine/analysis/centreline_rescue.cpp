// The rescue of branches hidden in the balls of a neighbour's path: step 5 of centreline.h,
// PieceTracer's last pass before its graph (piece_tracer.h).
#include <algorithm>
#include <cmath>

#include "analysis/piece_tracer.h"

namespace af::analysis::detail {

namespace {

// The rescue pass (step 5 of centreline.h) trusts its line-of-sight test only beside skeleton
// points less deep than this, in voxels: across a lumen under 2 voxels deep, background on the
// straight line to the axis means a vessel of its own; beside a wide lumen the line also leaves
// it across a bend, a bifurcation's crotch or a lobulated sac, where it proves nothing. (The
// phantom's hidden branches lie beside points 1 voxel deep; on avm_angio about 77 paths pass
// the test without this bound, 1893 segments, and 57 with it, 1853.)
constexpr double kRescueMaxDtVoxels = 2.0;

}  // namespace

// Candidates are the voxels outside every skeleton point's near zone, farthest (in hops from
// the root) first; each is traced back to the skeleton as in the main loop and kept when that
// path is no spur and its own voxels lie beside the skeleton, not in its lumen.
void PieceTracer::rescueHiddenBranches(const std::vector<int32_t>& targets, std::vector<std::vector<int32_t>>& paths) {
  if (paths.empty() || !o_.rescueHidden) return;
  NearestVoxel skeleton(g_.spacing);
  for (size_t l = 0; l < vox_.size(); ++l)
    if (onSkeleton_[l]) addToIndex(skeleton, int32_t(l));
  for (int32_t t : targets) {
    if (near_[size_t(t)]) continue;
    double lengthMm = 0.0;
    std::vector<int32_t> path = pathToSkeleton(t, lengthMm);
    // Its own voxels: those outside every near zone (the lumen of the vessels traced so far
    // and a voxel's margin).
    std::vector<int32_t> own;
    for (int32_t v : path)
      if (!near_[size_t(v)]) own.push_back(v);
    const int needed = std::max(1, o_.minBranchVoxels);
    const bool keep = lengthMm >= dtOf(path.back()) + double(o_.minBranchVoxels) * g_.minSpacing &&
                      int(own.size()) >= needed && besideSkeleton(own, skeleton) >= needed;
    // Its voxels are tried once, as a spur's are in the main loop: their near zone is marked.
    if (keep) path = joinWhereVisible(path, skeleton);
    invalidateAlong(keep ? path : own, true, false);
    if (!keep) continue;
    for (int32_t v : path)
      if (!onSkeleton_[size_t(v)]) {
        onSkeleton_[size_t(v)] = 1;
        addToIndex(skeleton, v);
      }
    paths.push_back(std::move(path));
  }
}

// A kept path, cut at its first voxel in a near zone that sees its nearest skeleton voxel
// through the lumen and joined to it by the straight line of voxels between them. In a wide
// lumen the shortest-path tree's chains meet the skeleton late: the path would run on for
// millimetres beside the traced centreline. Beside a thin vessel (the line crosses the
// background) it keeps following its own lumen to where the two meet.
std::vector<int32_t> PieceTracer::joinWhereVisible(const std::vector<int32_t>& path, const NearestVoxel& skeleton) const {
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    if (!near_[size_t(path[i])]) continue;
    const Vec3 a = position(path[i]);
    const NearestVoxel::Hit h = skeleton.nearest(int64_t(a.x), int64_t(a.y), int64_t(a.z));
    const Vec3 b(double(h.x), double(h.y), double(h.z));
    const int steps = int(std::max({std::abs(b.x - a.x), std::abs(b.y - a.y), std::abs(b.z - a.z)}));
    std::vector<int32_t> joined(path.begin(), path.begin() + ptrdiff_t(i) + 1);
    bool inside = true;
    for (int k = 1; k <= steps && inside; ++k) {  // 26-neighbours: one step along the longest axis at a time
      const Vec3 q = a + (b - a) * (double(k) / double(steps));
      const int64_t v = int64_t(std::lround(q.x)) + g_.dims.x * (int64_t(std::lround(q.y)) + g_.dims.y * int64_t(std::lround(q.z)));
      const int32_t li = index_[size_t(v)];
      inside = li >= 0 && piece_[size_t(li)] == id_;
      if (!inside) break;
      joined.push_back(local_[size_t(li)]);
      if (onSkeleton_[size_t(joined.back())]) break;
    }
    if (inside && onSkeleton_[size_t(joined.back())]) return joined;
  }
  return path;
}

void PieceTracer::addToIndex(NearestVoxel& index, int32_t l) const {
  const Vec3 p = position(l);
  index.add(l, int64_t(p.x), int64_t(p.y), int64_t(p.z));
}

// How many of the voxels (up to minBranchVoxels) see their nearest skeleton voxel, if it is
// less than kRescueMaxDtVoxels deep, across the background: a vessel of their own beside the
// traced one, not a bulge of its lumen (a straight line from a bulge to the axis stays in it).
int PieceTracer::besideSkeleton(const std::vector<int32_t>& voxels, const NearestVoxel& skeleton) const {
  const int needed = std::max(1, o_.minBranchVoxels);
  int count = 0;
  for (size_t i = 0; i < voxels.size() && count < needed; ++i) {
    const Vec3 a = position(voxels[i]);
    const NearestVoxel::Hit h = skeleton.nearest(int64_t(a.x), int64_t(a.y), int64_t(a.z));
    if (dtOf(h.id) >= kRescueMaxDtVoxels * g_.minSpacing) continue;
    const Vec3 b(double(h.x), double(h.y), double(h.z));
    const int steps = int(std::ceil(2.0 * glm::length(b - a)));  // half-voxel steps
    for (int k = 1; k < steps; ++k) {
      const Vec3 q = a + (b - a) * (double(k) / double(steps));
      const int64_t v = int64_t(std::lround(q.x)) + g_.dims.x * (int64_t(std::lround(q.y)) + g_.dims.y * int64_t(std::lround(q.z)));
      const int32_t li = index_[size_t(v)];
      if (li < 0 || piece_[size_t(li)] != id_) {
        ++count;
        break;
      }
    }
  }
  return count;
}

}  // namespace af::analysis::detail

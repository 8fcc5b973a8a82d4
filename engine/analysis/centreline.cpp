#include "analysis/centreline.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>

#include "analysis/distance_transform.h"
#include "analysis/nearest_voxel.h"
#include "segmentation/parallel.h"

namespace af::analysis {

const char* nodeKindName(NodeKind kind) { return kind == NodeKind::Branch ? "branch" : "end"; }

double segmentLengthMm(const CentrelineSegment& s) {
  double len = 0.0;
  for (size_t i = 1; i < s.pointsMm.size(); ++i) len += glm::length(s.pointsMm[i] - s.pointsMm[i - 1]);
  return len;
}

namespace {

// The rescue pass (step 5 of centreline.h) trusts its line-of-sight test only beside skeleton
// points less deep than this, in voxels: across a lumen under 2 voxels deep, background on the
// straight line to the axis means a vessel of its own; beside a wide lumen the line also leaves
// it across a bend, a bifurcation's crotch or a lobulated sac, where it proves nothing. (The
// phantom's hidden branches lie beside points 1 voxel deep; on avm_angio about 77 paths pass
// the test without this bound, 1893 segments, and 57 with it, 1853.)
constexpr double kRescueMaxDtVoxels = 2.0;

struct Grid {
  Dims3 dims;
  int64_t ox = 0, oy = 0, oz = 0;  // crop origin in the labels' grid
  Vec3 spacing{1.0};
  double minSpacing = 1.0;
  struct Step {
    int64_t offset;
    int dx, dy, dz;
    double lengthMm;
  };
  std::vector<Step> steps;  // the 26 neighbours
};

// One vessel piece: its voxels in breadth-first order from its lowest-index voxel.
class PieceTracer {
 public:
  // index: grid -> position in the mask's voxel list (-1 outside); dt, piece and local are per
  // list entry (local: the position within its piece while that piece is traced).
  PieceTracer(const Grid& g, const std::vector<int32_t>& index, const std::vector<float>& dt, const std::vector<int32_t>& piece,
              std::vector<int32_t>& local, const CentrelineOptions& o)
      : g_(g), index_(index), dt_(dt), piece_(piece), local_(local), o_(o) {}

  void trace(int32_t pieceId, const std::vector<int64_t>& voxels, CentrelineGraph& graph) {
    id_ = pieceId;
    vox_ = voxels;
    const int32_t n = int32_t(vox_.size());
    for (int32_t i = 0; i < n; ++i) local_[size_t(index_[size_t(vox_[size_t(i)])])] = i;
    const int32_t root = n - 1;  // last in breadth-first order: farthest from the first voxel
    std::vector<int32_t> hops = breadthFirst(root);
    shortestPathTree(root);
    std::vector<int32_t> targets(static_cast<size_t>(n));
    for (int32_t i = 0; i < n; ++i) targets[size_t(i)] = i;
    std::sort(targets.begin(), targets.end(), [&](int32_t a, int32_t b) {
      return hops[size_t(a)] != hops[size_t(b)] ? hops[size_t(a)] > hops[size_t(b)] : a < b;
    });
    valid_.assign(size_t(n), 1);
    near_.assign(size_t(n), 0);
    onSkeleton_.assign(size_t(n), 0);
    onSkeleton_[size_t(root)] = 1;
    invalidate(root, true);
    std::vector<std::vector<int32_t>> paths;
    for (int32_t t : targets) {
      if (!valid_[size_t(t)]) continue;
      std::vector<int32_t> path{t};
      double lengthMm = 0.0;
      for (int32_t cur = t; !onSkeleton_[size_t(cur)];) {
        const int32_t p = parent_[size_t(cur)];
        lengthMm += glm::length(position(p) - position(cur));
        path.push_back(p);
        cur = p;
      }
      const double junctionDt = dtOf(path.back());
      const bool keep = lengthMm >= junctionDt + double(o_.minBranchVoxels) * g_.minSpacing;
      invalidateAlong(path, keep);
      valid_[size_t(t)] = 0;
      if (!keep) continue;
      for (int32_t v : path) onSkeleton_[size_t(v)] = 1;
      paths.push_back(std::move(path));
    }
    rescueHiddenBranches(targets, paths);
    buildGraph(root, paths, graph);
    for (int64_t v : vox_) local_[size_t(index_[size_t(v)])] = -1;
  }

 private:
  Vec3 position(int32_t l) const {  // voxel coordinates in the crop
    const int64_t v = vox_[size_t(l)];
    return Vec3(double(v % g_.dims.x), double(v / g_.dims.x % g_.dims.y), double(v / (g_.dims.x * g_.dims.y)));
  }
  Vec3 positionMm(int32_t l) const { return position(l) * g_.spacing; }

  template <typename Visit>
  void forNeighbours(int64_t v, const Visit& visit) const {
    for (const Grid::Step& s : g_.steps) {  // the grid is padded: every neighbour exists
      const int32_t li = index_[size_t(v + s.offset)];
      if (li < 0 || piece_[size_t(li)] != id_) continue;
      visit(local_[size_t(li)], s.lengthMm);
    }
  }

  std::vector<int32_t> breadthFirst(int32_t from) const {
    std::vector<int32_t> hops(vox_.size(), -1);
    std::deque<int32_t> queue{from};
    hops[size_t(from)] = 0;
    while (!queue.empty()) {
      const int32_t c = queue.front();
      queue.pop_front();
      forNeighbours(vox_[size_t(c)], [&](int32_t nb, double) {
        if (hops[size_t(nb)] < 0) {
          hops[size_t(nb)] = hops[size_t(c)] + 1;
          queue.push_back(nb);
        }
      });
    }
    return hops;
  }

  void shortestPathTree(int32_t root) {
    const size_t n = vox_.size();
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    parent_.assign(n, -1);
    weight_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const double r = dtOf(int32_t(i)) / g_.minSpacing;
      weight_[i] = 1.0 / (r * r);
    }
    using Item = std::pair<double, int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    dist[size_t(root)] = 0.0;
    heap.push({0.0, root});
    while (!heap.empty()) {
      const double d = heap.top().first;  // not a structured binding: clang 14 cannot capture one
      const int32_t c = heap.top().second;
      heap.pop();
      if (d > dist[size_t(c)]) continue;
      forNeighbours(vox_[size_t(c)], [&](int32_t nb, double lengthMm) {
        const double nd = d + lengthMm * weight_[size_t(nb)];
        if (nd < dist[size_t(nb)] || (nd == dist[size_t(nb)] && c < parent_[size_t(nb)])) {
          dist[size_t(nb)] = nd;
          parent_[size_t(nb)] = c;
          heap.push({nd, nb});
        }
      });
    }
  }

  // Consecutive balls overlap almost wholly: one every dt (in voxels) along the path, and
  // the path's ends, remove the same voxels for a fraction of the work.
  void invalidateAlong(const std::vector<int32_t>& path, bool near, bool remove = true) {
    for (size_t i = 0, next = 0; i < path.size(); ++i) {
      if (i != next && i + 1 != path.size()) continue;
      invalidate(path[i], near, remove);
      next = i + std::max<size_t>(1, size_t(dtOf(path[i]) / g_.minSpacing));
    }
  }

  // Removes the candidates within invalidationScale dt + invalidationMm of voxel l and, for a
  // point of the skeleton (near), marks those within dt + a voxel as near it (the lumen and a
  // voxel's margin: rescueHiddenBranches looks for branches outside that).
  void invalidate(int32_t l, bool near, bool remove = true) {
    const double inval = o_.invalidationMm > 0.0 ? o_.invalidationMm : g_.minSpacing;
    const double r = remove ? o_.invalidationScale * dtOf(l) + inval : -1.0, rNear = near ? dtOf(l) + g_.minSpacing : -1.0;
    const double outer = std::max(r, rNear);
    const int64_t v = vox_[size_t(l)];
    const int64_t x = v % g_.dims.x, y = v / g_.dims.x % g_.dims.y, z = v / (g_.dims.x * g_.dims.y);
    const int64_t ey = int64_t(outer / g_.spacing.y), ez = int64_t(outer / g_.spacing.z);
    for (int64_t k = std::max<int64_t>(0, z - ez); k <= std::min(g_.dims.z - 1, z + ez); ++k) {
      const double dz = double(k - z) * g_.spacing.z;
      for (int64_t j = std::max<int64_t>(0, y - ey); j <= std::min(g_.dims.y - 1, y + ey); ++j) {
        const double dy = double(j - y) * g_.spacing.y;
        const double rest = r * r - dz * dz - dy * dy, restNear = rNear * rNear - dz * dz - dy * dy;
        const int64_t span = rest < 0.0 ? -1 : int64_t(std::sqrt(rest) / g_.spacing.x);
        const int64_t spanNear = near && restNear >= 0.0 ? int64_t(std::sqrt(restNear) / g_.spacing.x) : -1;
        const int64_t reach = std::max(span, spanNear);
        if (reach < 0) continue;
        const int64_t row = g_.dims.x * (j + g_.dims.y * k);
        for (int64_t i = std::max<int64_t>(0, x - reach); i <= std::min(g_.dims.x - 1, x + reach); ++i) {
          const int32_t li = index_[size_t(row + i)];
          if (li < 0 || piece_[size_t(li)] != id_) continue;
          const int32_t loc = local_[size_t(li)];
          const int64_t off = std::abs(i - x);
          if (off <= span) valid_[size_t(loc)] = 0;
          if (off <= spanNear) near_[size_t(loc)] = 1;
        }
      }
    }
  }

  // Step 5 of centreline.h: branches hidden in the balls of a neighbour's path. Candidates are
  // the voxels outside every skeleton point's near zone, farthest (in hops from the root) first;
  // each is traced back to the skeleton as in the main loop and kept when that path is no spur
  // and its own voxels lie beside the skeleton, not in its lumen.
  void rescueHiddenBranches(const std::vector<int32_t>& targets, std::vector<std::vector<int32_t>>& paths) {
    if (paths.empty() || !o_.rescueHidden) return;
    NearestVoxel skeleton(g_.spacing);
    for (size_t l = 0; l < vox_.size(); ++l)
      if (onSkeleton_[l]) addToIndex(skeleton, int32_t(l));
    for (int32_t t : targets) {
      if (near_[size_t(t)]) continue;
      std::vector<int32_t> path{t};
      double lengthMm = 0.0;
      for (int32_t cur = t; !onSkeleton_[size_t(cur)];) {
        const int32_t p = parent_[size_t(cur)];
        lengthMm += glm::length(positionMm(p) - positionMm(cur));
        path.push_back(p);
        cur = p;
      }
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
  std::vector<int32_t> joinWhereVisible(const std::vector<int32_t>& path, const NearestVoxel& skeleton) const {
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

  void addToIndex(NearestVoxel& index, int32_t l) const {
    const Vec3 p = position(l);
    index.add(l, int64_t(p.x), int64_t(p.y), int64_t(p.z));
  }

  // How many of the voxels (up to minBranchVoxels) see their nearest skeleton voxel, if it is
  // less than kRescueMaxDtVoxels deep, across the background: a vessel of their own beside the
  // traced one, not a bulge of its lumen (a straight line from a bulge to the axis stays in it).
  int besideSkeleton(const std::vector<int32_t>& voxels, const NearestVoxel& skeleton) const {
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

  void buildGraph(int32_t root, const std::vector<std::vector<int32_t>>& paths, CentrelineGraph& graph) const {
    if (paths.empty()) return;
    std::vector<int32_t> skel;
    std::vector<std::vector<int32_t>> adj;
    std::vector<int32_t> skelId(vox_.size(), -1);
    auto idOf = [&](int32_t l) {
      if (skelId[size_t(l)] < 0) {
        skelId[size_t(l)] = int32_t(skel.size());
        skel.push_back(l);
        adj.emplace_back();
      }
      return skelId[size_t(l)];
    };
    idOf(root);
    for (const auto& path : paths)
      for (size_t i = 0; i + 1 < path.size(); ++i) {
        const int32_t a = idOf(path[i]), b = idOf(path[i + 1]);
        adj[size_t(a)].push_back(b);
        adj[size_t(b)].push_back(a);
      }
    for (auto& a : adj) std::sort(a.begin(), a.end());
    std::vector<int32_t> nodeOf(skel.size(), -1);
    auto makeNode = [&](int32_t s) {
      if (nodeOf[size_t(s)] < 0) {
        CentrelineNode node;
        node.id = int(graph.nodes.size());
        node.kind = adj[size_t(s)].size() >= 3 ? NodeKind::Branch : NodeKind::End;
        node.pointMm = world(skel[size_t(s)]);
        nodeOf[size_t(s)] = node.id;
        graph.nodes.push_back(node);
      }
      return nodeOf[size_t(s)];
    };
    std::deque<int32_t> queue{0};
    makeNode(0);
    std::vector<uint8_t> done(skel.size(), 0);
    done[0] = 1;
    while (!queue.empty()) {
      const int32_t start = queue.front();
      queue.pop_front();
      for (int32_t next : adj[size_t(start)]) {
        if (done[size_t(next)]) continue;
        CentrelineSegment seg;
        seg.id = int(graph.segments.size());
        seg.fromNode = nodeOf[size_t(start)];
        std::vector<int32_t> chain{start};
        int32_t prev = start, cur = next;
        while (true) {
          chain.push_back(cur);
          done[size_t(cur)] = 1;
          if (adj[size_t(cur)].size() != 2) break;
          const int32_t n2 = adj[size_t(cur)][0] == prev ? adj[size_t(cur)][1] : adj[size_t(cur)][0];
          prev = cur;
          cur = n2;
        }
        seg.toNode = makeNode(cur);
        for (int32_t s : chain) {
          seg.pointsMm.push_back(world(skel[size_t(s)]));
          seg.radiusMm.push_back(dtOf(skel[size_t(s)]));
        }
        graph.segments.push_back(std::move(seg));
        queue.push_back(cur);
      }
    }
  }

  double dtOf(int32_t l) const { return double(dt_[size_t(index_[size_t(vox_[size_t(l)])])]); }

  Vec3 world(int32_t l) const {
    const Vec3 p = position(l) + Vec3(double(g_.ox), double(g_.oy), double(g_.oz));
    return transformPoint(worldFromVoxel_, p);
  }

 public:
  Mat4 worldFromVoxel_{1.0};

 private:
  const Grid& g_;
  const std::vector<int32_t>& index_;
  const std::vector<float>& dt_;
  const std::vector<int32_t>& piece_;
  std::vector<int32_t>& local_;
  const CentrelineOptions& o_;
  int32_t id_ = -1;
  std::vector<int64_t> vox_;
  std::vector<int32_t> parent_;
  std::vector<double> weight_;  // 1 / dt^2 (dt in voxels) per piece voxel
  std::vector<uint8_t> valid_, onSkeleton_, near_;
};

}  // namespace

Result<CentrelineGraph> extractCentrelines(const Volume& labels, const CentrelineOptions& o) {
  if (labels.type() != VoxelType::UInt8) return makeError(ErrorCode::InvalidArgument, "centrelines: the label map must be uint8");
  if (labels.voxelCount() <= 0 || labels.bytes().size() != size_t(labels.voxelCount()))
    return makeError(ErrorCode::InvalidArgument, "centrelines: the label map is empty");
  if (!(o.invalidationScale >= 0.0) || !(o.invalidationMm >= 0.0) || o.minBranchVoxels < 0 || o.minComponentVoxels < 1)
    return makeError(ErrorCode::InvalidArgument, "centrelines: invalid options (negative scale, length or size)");
  const Dims3& d = labels.dims();
  const uint8_t* lab = labels.data<uint8_t>();
  int64_t lo[3] = {d.x, d.y, d.z}, hi[3] = {-1, -1, -1};
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j) {
      const uint8_t* row = lab + d.x * (j + d.y * k);
      for (int64_t i = 0; i < d.x; ++i)
        if (row[i]) {
          lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i);
          lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
          lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
        }
    }
  CentrelineGraph graph;
  if (hi[0] < 0) return graph;
  Grid g;
  // The bounding box of the vessels with one voxel more all round, so that every neighbour of a
  // vessel voxel exists: a layer inside the image is background (index -1), one beyond it is
  // marked -2 (the vessel goes on outside the field of view, it is not the wall).
  for (int a = 0; a < 3; ++a) lo[a] -= 1, hi[a] += 1;
  g.ox = lo[0], g.oy = lo[1], g.oz = lo[2];
  g.dims = Dims3{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
  g.spacing = labels.spacingMm();
  g.minSpacing = std::min({g.spacing.x, g.spacing.y, g.spacing.z});
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy && !dz) continue;
        g.steps.push_back({dx + g.dims.x * (dy + g.dims.y * dz), dx, dy, dz,
                           glm::length(Vec3(dx, dy, dz) * g.spacing)});
      }
  const int64_t n = g.dims.count();
  // The vessel voxels as a list (in grid order) and a grid-wide index into it: every other
  // array is per vessel voxel, a few per cent of the grid.
  std::vector<int64_t> voxels;
  std::vector<int32_t> index(static_cast<size_t>(n), -1);
  for (int64_t k = 0; k < g.dims.z; ++k)
    for (int64_t j = 0; j < g.dims.y; ++j) {
      const int64_t gj = j + g.oy, gk = k + g.oz, base = g.dims.x * (j + g.dims.y * k);
      if (gj < 0 || gk < 0 || gj >= d.y || gk >= d.z) {
        std::fill(index.begin() + base, index.begin() + base + g.dims.x, -2);
        continue;
      }
      const uint8_t* row = lab + labels.index(0, gj, gk);
      for (int64_t i = 0; i < g.dims.x; ++i) {
        const int64_t gi = i + g.ox;
        if (gi < 0 || gi >= d.x) {
          index[size_t(base + i)] = -2;
        } else if (row[gi]) {
          index[size_t(base + i)] = int32_t(voxels.size());
          voxels.push_back(base + i);
        }
      }
    }
  if (voxels.size() >= size_t(std::numeric_limits<int32_t>::max()))
    return makeError(ErrorCode::InvalidArgument, "centrelines: too many vessel voxels");
  std::vector<float> dt = distanceToBackgroundMm(voxels, index, g.dims, g.spacing);
  for (float& v : dt)
    if (!std::isfinite(v)) v = 1e6f;  // a mask with no background: every voxel equally deep

  std::vector<int32_t> piece(voxels.size(), -1), local(voxels.size(), -1);
  int32_t pieces = 0;
  std::vector<std::vector<int64_t>> traced;  // the pieces large enough, in the order found
  std::vector<int32_t> tracedId;
  std::vector<int64_t> members;
  for (size_t first = 0; first < voxels.size(); ++first) {
    if (piece[first] >= 0) continue;
    const int32_t id = pieces++;
    members.assign(1, voxels[first]);
    piece[first] = id;
    for (size_t head = 0; head < members.size(); ++head) {
      const int64_t v = members[head];
      for (const Grid::Step& s : g.steps) {
        const int64_t nv = v + s.offset;
        const int32_t li = index[size_t(nv)];
        if (li >= 0 && piece[size_t(li)] < 0) {
          piece[size_t(li)] = id;
          members.push_back(nv);
        }
      }
    }
    if (int64_t(members.size()) >= o.minComponentVoxels) {
      traced.push_back(members);
      tracedId.push_back(id);
    }
  }
  // Pieces are independent: traced on the threads, largest first so that the big tree does not
  // start last, each into its own graph; the graphs are then joined in the order the pieces
  // were found, so ids do not depend on the thread count.
  std::vector<size_t> bySize(traced.size());
  for (size_t i = 0; i < bySize.size(); ++i) bySize[i] = i;
  std::stable_sort(bySize.begin(), bySize.end(), [&](size_t a, size_t b) { return traced[a].size() > traced[b].size(); });
  std::vector<CentrelineGraph> parts(traced.size());
  seg::parallelChunks(int64_t(traced.size()), 1, seg::resolveThreads(o.threads), [&](int64_t begin, int64_t end) {
    for (int64_t t = begin; t < end; ++t) {
      const size_t i = bySize[size_t(t)];
      PieceTracer tracer(g, index, dt, piece, local, o);
      tracer.worldFromVoxel_ = labels.worldFromVoxel();
      tracer.trace(tracedId[i], traced[i], parts[i]);
    }
  });
  for (CentrelineGraph& part : parts) {
    const int nodeBase = int(graph.nodes.size()), segBase = int(graph.segments.size());
    for (CentrelineNode& n : part.nodes) {
      n.id += nodeBase;
      graph.nodes.push_back(n);
    }
    for (CentrelineSegment& s : part.segments) {
      s.id += segBase;
      s.fromNode += nodeBase;
      s.toNode += nodeBase;
      graph.segments.push_back(std::move(s));
    }
  }
  return graph;
}

}  // namespace af::analysis

#include "analysis/piece_tracer.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>

namespace af::analysis::detail {

std::vector<int32_t> PieceTracer::pathToSkeleton(int32_t t, double& lengthMm) const {
  std::vector<int32_t> path{t};
  lengthMm = 0.0;
  for (int32_t cur = t; !onSkeleton_[size_t(cur)];) {
    const int32_t p = parent_[size_t(cur)];
    lengthMm += glm::length(positionMm(p) - positionMm(cur));
    path.push_back(p);
    cur = p;
  }
  return path;
}

void PieceTracer::trace(int32_t pieceId, const std::vector<int64_t>& voxels, CentrelineGraph& graph) {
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
    double lengthMm = 0.0;
    std::vector<int32_t> path = pathToSkeleton(t, lengthMm);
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

std::vector<int32_t> PieceTracer::breadthFirst(int32_t from) const {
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

void PieceTracer::shortestPathTree(int32_t root) {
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
void PieceTracer::invalidateAlong(const std::vector<int32_t>& path, bool near, bool remove) {
  for (size_t i = 0, next = 0; i < path.size(); ++i) {
    if (i != next && i + 1 != path.size()) continue;
    invalidate(path[i], near, remove);
    next = i + std::max<size_t>(1, size_t(dtOf(path[i]) / g_.minSpacing));
  }
}

// Removes the candidates within invalidationScale dt + invalidationMm of voxel l and, for a
// point of the skeleton (near), marks those within dt + a voxel as near it (the lumen and a
// voxel's margin: rescueHiddenBranches looks for branches outside that).
void PieceTracer::invalidate(int32_t l, bool near, bool remove) {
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

void PieceTracer::buildGraph(int32_t root, const std::vector<std::vector<int32_t>>& paths, CentrelineGraph& graph) const {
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

}  // namespace af::analysis::detail

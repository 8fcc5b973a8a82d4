#include "core/mesh_topology.h"

#include <algorithm>
#include <numeric>

namespace af {

namespace {

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Edge key with the direction bit: (min << 33) | (max << 1) | (a > b).
inline uint64_t edgeKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 33) | (uint64_t(b) << 1) : (uint64_t(b) << 33) | (uint64_t(a) << 1) | 1u;
}

// Number of link components around each vertex (1 for a manifold vertex).
int64_t countNonManifoldVertices(const Mesh& mesh) {
  const size_t nv = mesh.positionsMm.size();
  std::vector<uint32_t> start(nv + 1, 0);
  for (uint32_t v : mesh.indices) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<uint32_t, uint32_t>> link(mesh.indices.size());  // opposite edge per corner
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = mesh.indices[t + c];
      link[fill[v]++] = {mesh.indices[t + (c + 1) % 3], mesh.indices[t + (c + 2) % 3]};
    }
  int64_t bad = 0;
  std::vector<uint32_t> ids;
  for (size_t v = 0; v < nv; ++v) {
    const uint32_t b = start[v], e = start[v + 1];
    if (e - b <= 1) continue;
    ids.clear();
    for (uint32_t w = b; w < e; ++w) {
      ids.push_back(link[w].first);
      ids.push_back(link[w].second);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    UnionFind uf(ids.size());
    auto local = [&](uint32_t x) {
      return uint32_t(std::lower_bound(ids.begin(), ids.end(), x) - ids.begin());
    };
    for (uint32_t w = b; w < e; ++w) uf.unite(local(link[w].first), local(link[w].second));
    int roots = 0;
    for (uint32_t i = 0; i < ids.size(); ++i) roots += uf.find(i) == i;
    if (roots != 1) ++bad;
  }
  return bad;
}

}  // namespace

MeshTopology analyzeTopology(const Mesh& mesh) {
  MeshTopology t;
  t.triangles = int64_t(mesh.triangleCount());
  std::vector<uint8_t> used(mesh.positionsMm.size(), 0);
  std::vector<uint64_t> keys;
  keys.reserve(mesh.indices.size());
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
    used[a] = used[b] = used[c] = 1;
    if (a == b || b == c || a == c) ++t.degenerateTriangles;
    keys.push_back(edgeKey(a, b));
    keys.push_back(edgeKey(b, c));
    keys.push_back(edgeKey(c, a));
  }
  for (uint8_t u : used) (u ? t.vertices : t.unreferencedVertices)++;
  std::sort(keys.begin(), keys.end());
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    int forward = 0, backward = 0;
    while (j < keys.size() && (keys[j] >> 1) == (keys[i] >> 1)) (keys[j++] & 1u ? backward : forward)++;
    ++t.edges;
    const int uses = forward + backward;
    if (uses == 1) ++t.boundaryEdges;
    else if (uses > 2) ++t.nonManifoldEdges;
    else if (forward != 1) ++t.misorientedEdges;
    i = j;
  }
  t.nonManifoldVertices = countNonManifoldVertices(mesh);
  std::vector<int32_t> component;
  const int64_t all = vertexComponents(mesh, component);
  t.components = all - t.unreferencedVertices;  // an unreferenced vertex is its own component
  t.eulerCharacteristic = t.vertices - t.edges + t.triangles;
  return t;
}

int64_t vertexComponents(const Mesh& mesh, std::vector<int32_t>& componentOfVertex) {
  UnionFind uf(mesh.positionsMm.size());
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    uf.unite(mesh.indices[i], mesh.indices[i + 1]);
    uf.unite(mesh.indices[i], mesh.indices[i + 2]);
  }
  componentOfVertex.assign(mesh.positionsMm.size(), -1);
  int32_t next = 0;
  for (uint32_t v = 0; v < mesh.positionsMm.size(); ++v) {
    const uint32_t r = uf.find(v);
    if (componentOfVertex[r] < 0) componentOfVertex[r] = next++;
    componentOfVertex[v] = componentOfVertex[r];
  }
  return next;
}

double surfaceAreaMm2(const Mesh& mesh) {
  double area = 0.0;
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const Vec3 a(mesh.positionsMm[mesh.indices[i]]), b(mesh.positionsMm[mesh.indices[i + 1]]),
        c(mesh.positionsMm[mesh.indices[i + 2]]);
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  return area;
}

double enclosedVolumeMm3(const Mesh& mesh) {
  // Relative to the first vertex to keep the sum well conditioned far from the origin.
  if (mesh.positionsMm.empty()) return 0.0;
  const Vec3 o(mesh.positionsMm[0]);
  double six = 0.0;
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const Vec3 a = Vec3(mesh.positionsMm[mesh.indices[i]]) - o, b = Vec3(mesh.positionsMm[mesh.indices[i + 1]]) - o,
               c = Vec3(mesh.positionsMm[mesh.indices[i + 2]]) - o;
    six += glm::dot(a, glm::cross(b, c));
  }
  return six / 6.0;
}

}  // namespace af

#include "segmentation/mesh_decimation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>

namespace af::seg {

namespace {

struct Quadric {
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0, bx = 0, by = 0, bz = 0, c = 0;
  void addPlane(const Vec3& n, double d, double w) {
    xx += w * n.x * n.x; xy += w * n.x * n.y; xz += w * n.x * n.z;
    yy += w * n.y * n.y; yz += w * n.y * n.z; zz += w * n.z * n.z;
    bx += w * d * n.x; by += w * d * n.y; bz += w * d * n.z; c += w * d * d;
  }
  Quadric operator+(const Quadric& o) const {
    Quadric q = *this;
    q.xx += o.xx; q.xy += o.xy; q.xz += o.xz; q.yy += o.yy; q.yz += o.yz; q.zz += o.zz;
    q.bx += o.bx; q.by += o.by; q.bz += o.bz; q.c += o.c;
    return q;
  }
  double error(const Vec3& p) const {
    return xx * p.x * p.x + 2 * xy * p.x * p.y + 2 * xz * p.x * p.z + yy * p.y * p.y + 2 * yz * p.y * p.z +
           zz * p.z * p.z + 2 * (bx * p.x + by * p.y + bz * p.z) + c;
  }
  // Minimiser of the quadric when well conditioned.
  bool optimum(Vec3& p) const {
    const Mat3 a(xx, xy, xz, xy, yy, yz, xz, yz, zz);
    const double det = glm::determinant(a);
    const double scale = xx + yy + zz;
    if (!(std::fabs(det) > 1e-9 * scale * scale * scale)) return false;
    p = glm::inverse(a) * Vec3(-bx, -by, -bz);
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
};

struct Candidate {
  double cost;
  uint32_t u, v;  // u < v
  uint32_t versionU, versionV;
  bool operator>(const Candidate& o) const {
    if (cost != o.cost) return cost > o.cost;
    if (u != o.u) return u > o.u;
    return v > o.v;
  }
};

class Decimator {
 public:
  explicit Decimator(const Mesh& mesh) : pos_(mesh.vertexCount()), quadric_(mesh.vertexCount()),
                                         vtris_(mesh.vertexCount()), version_(mesh.vertexCount(), 0) {
    for (size_t i = 0; i < pos_.size(); ++i) pos_[i] = Vec3(mesh.positionsMm[i]);
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const std::array<uint32_t, 3> tri{mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
      const uint32_t id = uint32_t(tris_.size());
      tris_.push_back(tri);
      alive_.push_back(1);
      for (uint32_t v : tri) vtris_[v].push_back(id);
      const Vec3 n = glm::cross(pos_[tri[1]] - pos_[tri[0]], pos_[tri[2]] - pos_[tri[0]]);
      const double len = glm::length(n);
      if (len <= 0.0) continue;
      const Vec3 unit = n / len;
      for (uint32_t v : tri) quadric_[v].addPlane(unit, -glm::dot(unit, pos_[tri[0]]), 0.5 * len);
    }
    aliveCount_ = int64_t(tris_.size());
    for (uint32_t t = 0; t < tris_.size(); ++t)
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = tris_[t][e], b = tris_[t][(e + 1) % 3];
        if (a < b) push(a, b);  // each interior edge once (its other triangle has b -> a)
      }
  }

  int64_t run(int64_t budget, double minCos) {
    int64_t collapses = 0;
    while (aliveCount_ > budget && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (version_[c.u] != c.versionU || version_[c.v] != c.versionV) continue;
      if (tryCollapse(c.u, c.v, minCos)) ++collapses;
    }
    return collapses;
  }

  int64_t aliveTriangles() const { return aliveCount_; }

  void write(Mesh& mesh) const {
    std::vector<uint32_t> remap(pos_.size(), UINT32_MAX);
    Mesh out;
    for (uint32_t t = 0; t < tris_.size(); ++t) {
      if (!alive_[t]) continue;
      for (uint32_t v : tris_[t]) {
        if (remap[v] == UINT32_MAX) remap[v] = 0;
      }
    }
    uint32_t next = 0;
    for (uint32_t v = 0; v < pos_.size(); ++v)
      if (remap[v] != UINT32_MAX) {
        remap[v] = next++;
        out.positionsMm.push_back(glm::vec3(pos_[v]));
      }
    for (uint32_t t = 0; t < tris_.size(); ++t)
      if (alive_[t])
        for (uint32_t v : tris_[t]) out.indices.push_back(remap[v]);
    const bool normals = mesh.hasNormals();
    mesh = std::move(out);
    if (normals) computeVertexNormals(mesh);
  }

 private:
  std::vector<Vec3> pos_;
  std::vector<Quadric> quadric_;
  std::vector<std::array<uint32_t, 3>> tris_;
  std::vector<uint8_t> alive_;
  std::vector<std::vector<uint32_t>> vtris_;
  std::vector<uint32_t> version_;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap_;
  int64_t aliveCount_ = 0;

  Vec3 target(uint32_t u, uint32_t v, double& cost) const {
    const Quadric q = quadric_[u] + quadric_[v];
    Vec3 best;
    if (!q.optimum(best)) best = 0.5 * (pos_[u] + pos_[v]);
    cost = q.error(best);
    for (const Vec3& p : {pos_[u], pos_[v], 0.5 * (pos_[u] + pos_[v])}) {
      const double e = q.error(p);
      if (e < cost) {
        cost = e;
        best = p;
      }
    }
    return best;
  }

  void push(uint32_t a, uint32_t b) {
    const uint32_t u = std::min(a, b), v = std::max(a, b);
    double cost = 0.0;
    target(u, v, cost);
    heap_.push({cost, u, v, version_[u], version_[v]});
  }

  void neighbours(uint32_t v, std::vector<uint32_t>& out) const {
    out.clear();
    for (uint32_t t : vtris_[v])
      if (alive_[t])
        for (uint32_t w : tris_[t])
          if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  bool tryCollapse(uint32_t u, uint32_t v, double minCos) {
    std::vector<uint32_t> shared, opposite;
    for (uint32_t t : vtris_[u]) {
      if (!alive_[t]) continue;
      const auto& tri = tris_[t];
      if (tri[0] == v || tri[1] == v || tri[2] == v) {
        shared.push_back(t);
        for (uint32_t w : tri)
          if (w != u && w != v) opposite.push_back(w);
      }
    }
    if (shared.size() != 2 || opposite.size() != 2 || opposite[0] == opposite[1]) return false;
    std::vector<uint32_t> nu, nv, common;
    neighbours(u, nu);
    neighbours(v, nv);
    std::set_intersection(nu.begin(), nu.end(), nv.begin(), nv.end(), std::back_inserter(common));
    std::sort(opposite.begin(), opposite.end());
    if (common != opposite) return false;  // link condition
    if (int64_t(nu.size()) + int64_t(nv.size()) - 4 < 3) return false;  // degree of u after
    std::vector<uint32_t> tmp;
    for (uint32_t w : opposite) {
      neighbours(w, tmp);
      if (tmp.size() < 4) return false;
    }
    double cost = 0.0;
    const Vec3 p = target(u, v, cost);
    for (uint32_t x : {u, v})
      for (uint32_t t : vtris_[x]) {
        if (!alive_[t] || std::find(shared.begin(), shared.end(), t) != shared.end()) continue;
        std::array<Vec3, 3> before, after;
        for (int c = 0; c < 3; ++c) {
          before[c] = pos_[tris_[t][c]];
          after[c] = (tris_[t][c] == u || tris_[t][c] == v) ? p : before[c];
        }
        const Vec3 n0 = glm::cross(before[1] - before[0], before[2] - before[0]);
        const Vec3 n1 = glm::cross(after[1] - after[0], after[2] - after[0]);
        const double l0 = glm::length(n0), l1 = glm::length(n1);
        if (!(l1 > 1e-12 * (l0 + 1e-30)) || glm::dot(n0, n1) < minCos * l0 * l1) return false;
      }
    for (uint32_t t : shared) {
      alive_[t] = 0;
      --aliveCount_;
    }
    for (uint32_t t : vtris_[v]) {
      if (!alive_[t]) continue;
      for (uint32_t& w : tris_[t])
        if (w == v) w = u;
      vtris_[u].push_back(t);
    }
    vtris_[v].clear();
    std::vector<uint32_t> kept;
    for (uint32_t t : vtris_[u])
      if (alive_[t]) kept.push_back(t);
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    vtris_[u] = std::move(kept);
    pos_[u] = p;
    quadric_[u] = quadric_[u] + quadric_[v];
    ++version_[u];
    ++version_[v];
    neighbours(u, nu);
    for (uint32_t w : nu) push(u, w);
    return true;
  }
};

}  // namespace

Result<DecimationStats> decimateToBudget(Mesh& mesh, const DecimationOptions& o) {
  AF_TRY(validateMesh(mesh, "decimation"));
  if (o.maxTriangles < 4)
    return makeError(ErrorCode::InvalidArgument, "decimation: the triangle budget must be at least 4");
  DecimationStats s;
  s.trianglesBefore = int64_t(mesh.triangleCount());
  if (s.trianglesBefore <= o.maxTriangles) {
    s.trianglesAfter = s.trianglesBefore;
    s.budgetReached = true;
    return s;
  }
  Decimator d(mesh);
  s.collapses = d.run(o.maxTriangles, o.minNormalCosine);
  s.trianglesAfter = d.aliveTriangles();
  s.budgetReached = s.trianglesAfter <= o.maxTriangles;
  d.write(mesh);
  return s;
}

}  // namespace af::seg

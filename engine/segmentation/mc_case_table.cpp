#include "segmentation/mc_case_table.h"

#include <cstdlib>
#include <cstdio>
#include <functional>

#include "core/math.h"

namespace af::seg::detail {

namespace {

Vec3 cornerPos(int c) { return Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1); }

int edgeBetween(int a, int b) {
  const int diff = a ^ b;
  const int lo = a & b;  // the shared coordinates
  const int dx = lo & 1, dy = (lo >> 1) & 1, dz = (lo >> 2) & 1;
  if (diff == 1) return dy + 2 * dz;
  if (diff == 2) return 4 + dx + 2 * dz;
  return 8 + dx + 2 * dy;
}

}  // namespace

std::array<int, 2> edgeCorners(int e) {
  const int axis = e / 4, a = e % 4, u = a & 1, v = a >> 1;
  int c0 = 0;
  if (axis == 0) c0 = (u << 1) | (v << 2);
  if (axis == 1) c0 = u | (v << 2);
  if (axis == 2) c0 = u | (v << 1);
  return {c0, c0 | (1 << axis)};
}

namespace {

Vec3 edgeMid(int e) {
  const auto c = edgeCorners(e);
  return 0.5 * (cornerPos(c[0]) + cornerPos(c[1]));
}

// Bit mask of the two faces that contain edge e.
int edgeFaces(int e) {
  const auto c = edgeCorners(e);
  int mask = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (axis == e / 4) continue;
    const int side = (c[0] >> axis) & 1;
    mask |= 1 << (2 * axis + side);
  }
  return mask;
}

struct Segment {
  int from, to;
};

// Directed segments of one face: inside on the left seen from outside the cube (n x d . s > 0).
void faceSegments(int face, int config, bool join, std::vector<Segment>& out) {
  const auto q = faceCorners(face);
  bool in[4];
  for (int i = 0; i < 4; ++i) in[i] = (config >> q[i]) & 1;
  std::vector<std::array<int, 2>> pairs;  // pairs of crossing edges
  const bool ambiguous = in[0] == in[2] && in[1] == in[3] && in[0] != in[1];
  if (ambiguous) {
    // Cut off the two corners that are not joined across the face centre.
    const int first = (in[0] != join) ? 0 : 1;  // corners cut off: first and first + 2
    for (int c : {first, first + 2})
      pairs.push_back({edgeBetween(q[(c + 3) % 4], q[c]), edgeBetween(q[c], q[(c + 1) % 4])});
  } else {
    std::vector<int> crossing;
    for (int i = 0; i < 4; ++i)
      if (in[i] != in[(i + 1) % 4]) crossing.push_back(edgeBetween(q[i], q[(i + 1) % 4]));
    if (crossing.size() == 2) pairs.push_back({crossing[0], crossing[1]});
  }
  const int axis = face / 2, side = face % 2;
  Vec3 n(0.0);
  n[axis] = side ? 1.0 : -1.0;
  for (const auto& p : pairs) {
    const Vec3 a = edgeMid(p[0]), b = edgeMid(p[1]);
    const auto ec = edgeCorners(p[0]);
    const int insideCorner = ((config >> ec[0]) & 1) ? ec[0] : ec[1];
    const Vec3 s = cornerPos(insideCorner) - 0.5 * (a + b);
    const bool forward = glm::dot(glm::cross(n, b - a), s) > 0.0;
    out.push_back(forward ? Segment{p[0], p[1]} : Segment{p[1], p[0]});
  }
}

// Triangulates a loop so that no diagonal joins two vertices on a common cube face.
bool triangulate(const std::vector<int>& loop, std::vector<std::array<int, 3>>& tris) {
  const int n = int(loop.size());
  auto okDiagonal = [&](int i, int j) {
    const int d = (j - i + n) % n;
    if (d == 1 || d == n - 1) return true;  // a loop edge, not a diagonal
    return (edgeFaces(loop[i]) & edgeFaces(loop[j])) == 0;
  };
  // Polygon given by loop indices; pick apex k for base (first, last), recurse.
  std::function<bool(const std::vector<int>&, std::vector<std::array<int, 3>>&)> rec =
      [&](const std::vector<int>& poly, std::vector<std::array<int, 3>>& acc) -> bool {
    const int m = int(poly.size());
    if (m < 3) return true;
    for (int k = 1; k < m - 1; ++k) {
      if (!okDiagonal(poly[0], poly[k]) || !okDiagonal(poly[k], poly[m - 1])) continue;
      std::vector<std::array<int, 3>> trial = acc;
      trial.push_back({poly[0], poly[k], poly[m - 1]});
      std::vector<int> left(poly.begin(), poly.begin() + k + 1), right(poly.begin() + k, poly.end());
      if (rec(left, trial) && rec(right, trial)) {
        acc = trial;
        return true;
      }
    }
    return false;
  };
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  std::vector<std::array<int, 3>> acc;
  if (!rec(idx, acc)) return false;
  for (const auto& t : acc) tris.push_back({loop[t[0]], loop[t[1]], loop[t[2]]});
  return true;
}

McCase buildCase(int config, int joinBits) {
  std::vector<Segment> segs;
  for (int f = 0; f < 6; ++f) faceSegments(f, config, (joinBits >> f) & 1, segs);
  int next[12];
  for (int& x : next) x = -1;
  for (const Segment& s : segs) next[s.from] = s.to;
  bool done[12] = {};
  std::vector<std::array<int, 3>> tris;
  McCase c;
  for (const Segment& s : segs) {
    if (done[s.from]) continue;
    std::vector<int> loop;
    for (int e = s.from; !done[e]; e = next[e]) {
      done[e] = true;
      loop.push_back(e);
      if (next[e] < 0) std::abort();  // every crossing edge starts exactly one segment
    }
    if (triangulate(loop, tris)) continue;
    if (c.centreCount >= kMaxCaseCentres) std::abort();
    const int centre = kCentreEdge + c.centreCount;
    uint16_t bits = 0;
    for (size_t i = 0; i < loop.size(); ++i) {
      bits = uint16_t(bits | (1u << loop[i]));
      tris.push_back({loop[i], loop[(i + 1) % loop.size()], centre});
    }
    c.centreLoops[c.centreCount++] = bits;
  }
  if (tris.size() > size_t(kMaxCaseTriangles)) std::abort();
  c.triangleCount = uint8_t(tris.size());
  for (size_t t = 0; t < tris.size(); ++t) {
    // Loops run with the inside on their left seen from outside the cube, which winds the
    // triangles towards the inside: emit them reversed so that they face outward.
    c.edges[3 * t + 0] = uint8_t(tris[t][0]);
    c.edges[3 * t + 1] = uint8_t(tris[t][2]);
    c.edges[3 * t + 2] = uint8_t(tris[t][1]);
  }
  return c;
}

McTable buildTable() {
  McTable table;
  table.cases.resize(256 * 64);
  for (int config = 0; config < 256; ++config) {
    int amb = 0;
    for (int f = 0; f < 6; ++f) {
      const auto q = faceCorners(f);
      bool in[4];
      for (int i = 0; i < 4; ++i) in[i] = (config >> q[i]) & 1;
      if (in[0] == in[2] && in[1] == in[3] && in[0] != in[1]) amb |= 1 << f;
    }
    table.ambiguousFaces[size_t(config)] = uint8_t(amb);
    for (int bits = 0; bits < 64; ++bits)
      if ((bits & ~amb) == 0) table.cases[size_t(config) * 64 + size_t(bits)] = buildCase(config, bits);
  }
  return table;
}

}  // namespace

std::array<int, 4> faceCorners(int face) {
  const int axis = face / 2, side = face % 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
  const int base = side << axis;
  return {base, base | (1 << u), base | (1 << u) | (1 << v), base | (1 << v)};
}

const McTable& mcTable() {
  static const McTable table = buildTable();
  return table;
}

}  // namespace af::seg::detail

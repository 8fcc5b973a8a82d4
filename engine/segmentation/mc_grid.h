// Internal to marching_cubes.cpp: the passes of the extraction over one volume of voxel type T.
//
// Layout. Every voxel row (j, k) gets a bitmask of inside voxels with one pad bit on each side
// (bit b = voxel i + 1). Cubes are indexed by their lower corner (ci, cj, ck) in [-1, n-1], so
// the pads close the surface. Voxel row (j, k) owns the crossed edges towards +x, +y and +z of
// its voxels, plus those towards the -y pad (j = 0) and the -z pad (k = 0); its vertices are
// numbered in the groups X, +Y, -Y, +Z, -Z, each by increasing x, after all earlier rows. The
// vertex on a cube edge is found by a popcount rank in the owning row's crossing mask.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "core/mesh.h"
#include "core/volume.h"
#include "segmentation/mc_case_table.h"
#include "segmentation/stored_threshold.h"

namespace af::seg::detail {

struct McTotals {
  int64_t vertices = 0, triangles = 0;
};

struct McRow {
  uint32_t nX = 0, nYp = 0, nYm = 0, nZp = 0, nZm = 0;
  uint64_t base = 0;
  uint32_t total() const { return nX + nYp + nYm + nZp + nZm; }
};

inline int popcount(uint64_t x) { return std::popcount(x); }

template <typename T>
class McGrid {
 public:
  McGrid(const Volume& volume, double isoValue, const Volume* mask)
      : nx(volume.dims().x), ny(volume.dims().y), nz(volume.dims().z), words((nx + 2 + 63) / 64),
        data_(volume.data<T>()), mask_(mask ? mask->data<uint8_t>() : nullptr), table_(mcTable()) {
    const double slope = volume.rescaleSlope();
    const double isoStored = (isoValue - volume.rescaleIntercept()) / slope;
    sign_ = slope > 0.0 ? 1.0 : -1.0;
    isoG_ = sign_ * isoStored;
    isoBelow_ = isoG_ - 1e-9 * (1.0 + std::fabs(isoG_));
    range_ = storedAtLeast<T>(volume, isoValue);
    const Mat4& m = volume.worldFromVoxel();
    worldFromVoxel_ = m;
    const Mat3 linear(m);
    normalFrom_ = glm::transpose(glm::inverse(linear));
    flip_ = glm::determinant(linear) < 0.0;
    bits_.assign(size_t(ny * nz * words + words), 0);
    rowAny_.assign(size_t(ny * nz), 0);
    rows_.assign(size_t(ny * nz), McRow{});
    cubeTris_.assign(size_t((ny + 1) * (nz + 1)), 0);
    cubeBase_.assign(size_t((ny + 1) * (nz + 1)), 0);
    cubeExtras_.assign(size_t((ny + 1) * (nz + 1)), 0);
    extraBase_.assign(size_t((ny + 1) * (nz + 1)), 0);
  }

  const int64_t nx, ny, nz, words;

  void classifySlices(int64_t k0, int64_t k1) {
    std::vector<uint8_t> flags(static_cast<size_t>(words * 64 + 64), 0);
    const int64_t n = nx, w64 = (nx + 63) / 64;
    for (int64_t k = k0; k < k1; ++k)
      for (int64_t j = 0; j < ny; ++j) {
        const int64_t offset = n * (j + ny * k);
        classifyRow(data_ + offset, mask_ ? mask_ + offset : nullptr, flags.data(), n, range_);
        uint64_t* p = bits_.data() + (k * ny + j) * words;
        uint64_t any = 0;
        for (int64_t w = 0; w < w64; ++w) {
          uint64_t word = 0;
          for (int g = 0; g < 8; ++g) {
            uint64_t x;
            std::memcpy(&x, flags.data() + w * 64 + g * 8, 8);
            word |= ((x * 0x0102040810204080ULL) >> 56) << (8 * g);
          }
          any |= word;
          p[w] |= word << 1;
          if (w + 1 < words) p[w + 1] |= word >> 63;
        }
        rowAny_[size_t(k * ny + j)] = any != 0;
      }
  }

  // Inside flags of one row (0/1 bytes); bytes past n stay 0. Restrict pointers and locals let
  // GCC vectorise the comparison.
  static void classifyRow(const T* __restrict src, const uint8_t* __restrict mask, uint8_t* __restrict flags,
                          int64_t n, StoredAtLeast<T> range) {
    if (mask) {
      for (int64_t i = 0; i < n; ++i) flags[i] = uint8_t(range.contains(src[i]) & (mask[i] != 0));
    } else {
      for (int64_t i = 0; i < n; ++i) flags[i] = uint8_t(range.contains(src[i]));
    }
  }

  void countSlices(int64_t s0, int64_t s1) {
    std::vector<uint64_t> active(static_cast<size_t>(words));
    for (int64_t s = s0; s < s1; ++s) {
      if (s < nz) countVoxelRows(s);
      const int64_t ck = s - 1;
      for (int64_t cj = -1; cj < ny; ++cj) {
        if (!cubeRowActive(cj, ck, active.data())) continue;
        uint32_t tris = 0, extras = 0;
        forEachActiveCube(cj, ck, active.data(), [&](int64_t ci, int config) {
          const McCase& c = table_.at(config, joinBits(config, ci, cj, ck));
          tris += c.triangleCount;
          extras += c.centreCount;
        });
        cubeTris_[size_t(cubeRowIndex(cj, ck))] = tris;
        cubeExtras_[size_t(cubeRowIndex(cj, ck))] = extras;
      }
    }
  }

  Result<McTotals> prefixSums() {
    McTotals t;
    for (McRow& r : rows_) {
      r.base = uint64_t(t.vertices);
      t.vertices += r.total();
    }
    for (size_t c = 0; c < cubeTris_.size(); ++c) {
      cubeBase_[c] = uint64_t(t.triangles);
      t.triangles += cubeTris_[c];
    }
    // Loop centres (rare) are numbered after every edge vertex, in cube-row order.
    for (size_t c = 0; c < cubeExtras_.size(); ++c) {
      extraBase_[c] = uint64_t(t.vertices);
      t.vertices += cubeExtras_[c];
    }
    if (t.vertices >= int64_t(std::numeric_limits<uint32_t>::max()))
      return makeError(ErrorCode::Unsupported, "iso-surface: " + std::to_string(t.vertices) +
                                                   " vertices exceed 32-bit indices");
    return t;
  }

  void fillSlices(int64_t s0, int64_t s1, Mesh& mesh) {
    std::vector<uint64_t> active(static_cast<size_t>(words)), masks(static_cast<size_t>(8 * words));
    std::vector<uint32_t> prefix(static_cast<size_t>(8 * words));
    uint64_t base[8];
    for (int64_t s = s0; s < s1; ++s) {
      if (s < nz) fillVoxelRows(s, mesh);
      const int64_t ck = s - 1;
      for (int64_t cj = -1; cj < ny; ++cj) {
        const int64_t cr = cubeRowIndex(cj, ck);
        if (cubeTris_[size_t(cr)] == 0) continue;
        cubeRowActive(cj, ck, active.data());
        buildEdgeLookup(cj, ck, masks.data(), prefix.data(), base);
        uint32_t* out = mesh.indices.data() + 3 * cubeBase_[size_t(cr)];
        uint64_t extraId = extraBase_[size_t(cr)];
        forEachActiveCube(cj, ck, active.data(), [&](int64_t ci, int config) {
          const McCase& c = table_.at(config, joinBits(config, ci, cj, ck));
          const int64_t b = ci + 1;
          uint64_t centreIds[kMaxCaseCentres] = {};
          for (int n = 0; n < c.centreCount; ++n) {
            centreIds[n] = extraId++;
            emitCentre(mesh, centreIds[n], c.centreLoops[size_t(n)], config, ci, cj, ck);
          }
          for (int t = 0; t < c.triangleCount; ++t) {
            uint32_t v[3];
            for (int e = 0; e < 3; ++e) {
              const int edge = c.edges[size_t(3 * t + e)];
              if (edge >= kCentreEdge) {
                v[e] = uint32_t(centreIds[edge - kCentreEdge]);
                continue;
              }
              int group;
              int64_t bit = b;
              if (edge < 4) group = edge;
              else if (edge < 8) { group = 4 + ((edge - 4) >> 1); bit += (edge - 4) & 1; }
              else { group = 6 + ((edge - 8) >> 1); bit += (edge - 8) & 1; }
              const size_t w = size_t(group * words + (bit >> 6));
              v[e] = uint32_t(base[group] + prefix[w] + uint64_t(popcount(masks[w] & ((1ULL << (bit & 63)) - 1))));
            }
            out[0] = v[0];
            out[1] = flip_ ? v[2] : v[1];
            out[2] = flip_ ? v[1] : v[2];
            out += 3;
          }
        });
      }
    }
  }

 private:
  const T* data_;
  const uint8_t* mask_;
  const McTable& table_;
  double sign_ = 1.0, isoG_ = 0.0, isoBelow_ = 0.0;
  StoredAtLeast<T> range_;
  Mat4 worldFromVoxel_{1.0};
  Mat3 normalFrom_{1.0};
  bool flip_ = false;
  std::vector<uint64_t> bits_;  // ny * nz rows of `words`, then one zero row for the pads
  std::vector<uint8_t> rowAny_;
  std::vector<McRow> rows_;
  std::vector<uint32_t> cubeTris_;
  std::vector<uint64_t> cubeBase_;
  std::vector<uint32_t> cubeExtras_;
  std::vector<uint64_t> extraBase_;

  bool realRow(int64_t j, int64_t k) const { return j >= 0 && j < ny && k >= 0 && k < nz; }
  const uint64_t* row(int64_t j, int64_t k) const {
    return bits_.data() + (realRow(j, k) ? (k * ny + j) * words : ny * nz * words);
  }
  bool any(int64_t j, int64_t k) const { return realRow(j, k) && rowAny_[size_t(k * ny + j)]; }
  int64_t cubeRowIndex(int64_t cj, int64_t ck) const { return (ck + 1) * (ny + 1) + (cj + 1); }
  static uint64_t shr1(const uint64_t* p, int64_t w, int64_t words) {
    return (p[w] >> 1) | (w + 1 < words ? p[w + 1] << 63 : 0);
  }
  static int bitAt(const uint64_t* p, int64_t b) { return int((p[b >> 6] >> (b & 63)) & 1); }

  double g(int64_t index) const { return sign_ * double(data_[index]); }

  void countVoxelRows(int64_t k) {
    for (int64_t j = 0; j < ny; ++j) {
      if (!any(j, k) && !any(j + 1, k) && !any(j, k + 1)) continue;
      const uint64_t *p = row(j, k), *py = row(j + 1, k), *pz = row(j, k + 1);
      McRow& r = rows_[size_t(k * ny + j)];
      for (int64_t w = 0; w < words; ++w) {
        r.nX += uint32_t(popcount(p[w] ^ shr1(p, w, words)));
        r.nYp += uint32_t(popcount(p[w] ^ py[w]));
        r.nZp += uint32_t(popcount(p[w] ^ pz[w]));
        if (j == 0) r.nYm += uint32_t(popcount(p[w]));
        if (k == 0) r.nZm += uint32_t(popcount(p[w]));
      }
    }
  }

  // Active cubes of cube row (cj, ck): some but not all of the 8 corners inside.
  bool cubeRowActive(int64_t cj, int64_t ck, uint64_t* active) const {
    if (!any(cj, ck) && !any(cj + 1, ck) && !any(cj, ck + 1) && !any(cj + 1, ck + 1)) return false;
    const uint64_t *a = row(cj, ck), *b = row(cj + 1, ck), *c = row(cj, ck + 1), *d = row(cj + 1, ck + 1);
    uint64_t found = 0;
    for (int64_t w = 0; w < words; ++w) {
      const uint64_t o = a[w] | b[w] | c[w] | d[w], n = a[w] & b[w] & c[w] & d[w];
      const uint64_t o1 = w + 1 < words ? a[w + 1] | b[w + 1] | c[w + 1] | d[w + 1] : 0;
      const uint64_t n1 = w + 1 < words ? a[w + 1] & b[w + 1] & c[w + 1] & d[w + 1] : 0;
      const uint64_t anyIn = o | (o >> 1) | (o1 << 63), allIn = n & ((n >> 1) | (n1 << 63));
      active[w] = anyIn & ~allIn;
      found |= active[w];
    }
    return found != 0;
  }

  template <typename F>
  void forEachActiveCube(int64_t cj, int64_t ck, const uint64_t* active, const F& f) const {
    const uint64_t *a = row(cj, ck), *b = row(cj + 1, ck), *c = row(cj, ck + 1), *d = row(cj + 1, ck + 1);
    for (int64_t w = 0; w < words; ++w)
      for (uint64_t m = active[w]; m; m &= m - 1) {
        const int64_t bit = w * 64 + std::countr_zero(m);
        const int config = bitAt(a, bit) | bitAt(a, bit + 1) << 1 | bitAt(b, bit) << 2 | bitAt(b, bit + 1) << 3 |
                           bitAt(c, bit) << 4 | bitAt(c, bit + 1) << 5 | bitAt(d, bit) << 6 |
                           bitAt(d, bit + 1) << 7;
        f(bit - 1, config);
      }
  }

  // Asymptotic decider on the ambiguous faces: join the inside pair when the bilinear saddle
  // is inside. Both cubes sharing a face see the same four values, hence the same decision.
  int joinBits(int config, int64_t ci, int64_t cj, int64_t ck) const {
    const int amb = table_.ambiguousFaces[size_t(config)];
    if (amb == 0) return 0;
    int bits = 0;
    for (int f = 0; f < 6; ++f) {
      if (!((amb >> f) & 1)) continue;
      const auto q = faceCorners(f);
      double v[4];
      for (int n = 0; n < 4; ++n) {
        const int c = q[size_t(n)];
        const int64_t idx = (ci + (c & 1)) + nx * ((cj + ((c >> 1) & 1)) + ny * (ck + ((c >> 2) & 1)));
        const double x = g(idx);
        v[n] = ((config >> c) & 1) ? x : std::min(x, isoBelow_);
      }
      const double saddle = (v[0] * v[2] - v[1] * v[3]) / (v[0] + v[2] - v[1] - v[3]);
      if (saddle >= isoG_) bits |= 1 << f;
    }
    return bits;
  }

  void buildEdgeLookup(int64_t cj, int64_t ck, uint64_t* masks, uint32_t* prefix, uint64_t* base) const {
    auto fill = [&](int group, const uint64_t* p, const uint64_t* q, bool xCross, uint64_t b) {
      uint64_t* m = masks + group * words;
      uint32_t running = 0;
      for (int64_t w = 0; w < words; ++w) {
        m[w] = xCross ? (p[w] ^ shr1(p, w, words)) : (q ? p[w] ^ q[w] : p[w]);
        prefix[group * words + w] = running;
        running += uint32_t(popcount(m[w]));
      }
      base[group] = b;
    };
    const uint64_t* zero = row(-1, -1);
    for (int g = 0; g < 8; ++g) base[g] = 0;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy) {
        const int64_t j = cj + dy, k = ck + dz;
        if (realRow(j, k)) fill(dy + 2 * dz, row(j, k), nullptr, true, rows_[size_t(k * ny + j)].base);
        else fill(dy + 2 * dz, zero, nullptr, false, 0);
      }
    for (int dz = 0; dz < 2; ++dz) {
      const int64_t k = ck + dz;
      if (cj >= 0 && realRow(cj, k)) {
        const McRow& r = rows_[size_t(k * ny + cj)];
        fill(4 + dz, row(cj, k), row(cj + 1, k), false, r.base + r.nX);
      } else if (cj < 0 && realRow(0, k)) {
        const McRow& r = rows_[size_t(k * ny)];
        fill(4 + dz, row(0, k), nullptr, false, r.base + r.nX + r.nYp);
      } else {
        fill(4 + dz, zero, nullptr, false, 0);
      }
    }
    for (int dy = 0; dy < 2; ++dy) {
      const int64_t j = cj + dy;
      if (ck >= 0 && realRow(j, ck)) {
        const McRow& r = rows_[size_t(ck * ny + j)];
        fill(6 + dy, row(j, ck), row(j, ck + 1), false, r.base + r.nX + r.nYp + r.nYm);
      } else if (ck < 0 && realRow(j, 0)) {
        const McRow& r = rows_[size_t(j)];
        fill(6 + dy, row(j, 0), nullptr, false, r.base + r.nX + r.nYp + r.nYm + r.nZp);
      } else {
        fill(6 + dy, zero, nullptr, false, 0);
      }
    }
  }

  // Central differences of the stored field (one-sided at the grid border), voxel units.
  void gradient(int64_t i, int64_t j, int64_t k, double out[3]) const {
    const int64_t idx = i + nx * (j + ny * k), sy = nx, sz = nx * ny;
    if (i > 0 && j > 0 && k > 0 && i + 1 < nx && j + 1 < ny && k + 1 < nz) {
      const T* d = data_ + idx;
      out[0] = 0.5 * sign_ * (double(d[1]) - double(d[-1]));
      out[1] = 0.5 * sign_ * (double(d[sy]) - double(d[-sy]));
      out[2] = 0.5 * sign_ * (double(d[sz]) - double(d[-sz]));
      return;
    }
    const int64_t c[3] = {i, j, k}, n[3] = {nx, ny, nz}, stride[3] = {1, sy, sz};
    for (int a = 0; a < 3; ++a) {
      const int64_t lo = c[a] > 0 ? 1 : 0, hi = c[a] + 1 < n[a] ? 1 : 0;
      out[a] = lo + hi ? (g(idx + hi * stride[a]) - g(idx - lo * stride[a])) / double(lo + hi) : 0.0;
    }
  }

  // Vertex on the edge from inside voxel (i, j, k) one step along `axis` in direction `dir`.
  void vertexAt(int64_t i, int64_t j, int64_t k, int axis, int dir, glm::vec3& position, glm::vec3* normal) const {
    const int64_t c[3] = {i, j, k}, n[3] = {nx, ny, nz}, stride[3] = {1, nx, nx * ny};
    const int64_t idx = i + nx * (j + ny * k);
    const bool pad = c[axis] + dir < 0 || c[axis] + dir >= n[axis];
    const double gIn = g(idx);
    double t = 0.5;
    const int64_t out = idx + dir * stride[axis];
    if (!pad) {
      const double gOut = g(out);
      if (gOut < isoG_) t = (isoG_ - gIn) / (gOut - gIn);
    }
    double p[3] = {double(i), double(j), double(k)};
    p[axis] += dir * t;
    const Mat4& m = worldFromVoxel_;
    position = glm::vec3(m[0][0] * p[0] + m[1][0] * p[1] + m[2][0] * p[2] + m[3][0],
                         m[0][1] * p[0] + m[1][1] * p[1] + m[2][1] * p[2] + m[3][1],
                         m[0][2] * p[0] + m[1][2] * p[1] + m[2][2] * p[2] + m[3][2]);
    if (!normal) return;
    double gi[3], go[3];
    gradient(i, j, k, gi);
    if (!pad) {
      int64_t o[3] = {i, j, k};
      o[axis] += dir;
      gradient(o[0], o[1], o[2], go);
      for (int a = 0; a < 3; ++a) gi[a] += t * (go[a] - gi[a]);
    }
    Vec3 nw = -(normalFrom_ * Vec3(gi[0], gi[1], gi[2]));
    double len = glm::length(nw);
    if (!(len > 0.0)) {  // flat field: fall back to the edge direction, inside to outside
      Vec3 e(0.0);
      e[axis] = dir;
      nw = Mat3(worldFromVoxel_) * e;
      len = glm::length(nw);
    }
    *normal = glm::vec3(nw / len);
  }

  void emitVertex(Mesh& mesh, uint64_t id, int64_t i, int64_t j, int64_t k, int axis, int dir) const {
    vertexAt(i, j, k, axis, dir, mesh.positionsMm[id], mesh.normals.empty() ? nullptr : &mesh.normals[id]);
  }

  // A loop centre: the mean of its loop's vertices, recomputed here (not read back) so that no
  // pass depends on rows another thread fills.
  void emitCentre(Mesh& mesh, uint64_t id, uint16_t loopEdges, int config, int64_t ci, int64_t cj, int64_t ck) const {
    Vec3 p(0.0), nsum(0.0);
    int count = 0;
    for (int e = 0; e < 12; ++e) {
      if (!((loopEdges >> e) & 1)) continue;
      const auto corners = edgeCorners(e);
      const bool firstInside = (config >> corners[0]) & 1;
      const int c = firstInside ? corners[0] : corners[1];
      glm::vec3 pos, nrm;
      vertexAt(ci + (c & 1), cj + ((c >> 1) & 1), ck + ((c >> 2) & 1), e / 4, firstInside ? +1 : -1, pos,
               mesh.normals.empty() ? nullptr : &nrm);
      p += Vec3(pos);
      if (!mesh.normals.empty()) nsum += Vec3(nrm);
      ++count;
    }
    mesh.positionsMm[id] = glm::vec3(p / double(count));
    if (!mesh.normals.empty()) {
      const double len = glm::length(nsum);
      mesh.normals[id] = len > 0.0 ? glm::vec3(nsum / len) : glm::vec3(0.0f);
    }
  }

  void fillVoxelRows(int64_t k, Mesh& mesh) const {
    for (int64_t j = 0; j < ny; ++j) {
      const McRow& r = rows_[size_t(k * ny + j)];
      if (r.total() == 0) continue;
      const uint64_t *p = row(j, k), *py = row(j + 1, k), *pz = row(j, k + 1);
      uint64_t id = r.base;
      for (int64_t w = 0; w < words; ++w)  // X: padded bits b, b + 1 = voxels b - 1, b
        for (uint64_t m = p[w] ^ shr1(p, w, words); m; m &= m - 1) {
          const int64_t b = w * 64 + std::countr_zero(m);
          if (bitAt(p, b)) emitVertex(mesh, id++, b - 1, j, k, 0, +1);
          else emitVertex(mesh, id++, b, j, k, 0, -1);
        }
      for (int64_t w = 0; w < words; ++w)
        for (uint64_t m = p[w] ^ py[w]; m; m &= m - 1) {
          const int64_t i = w * 64 + std::countr_zero(m) - 1;
          if (bitAt(p, i + 1)) emitVertex(mesh, id++, i, j, k, 1, +1);
          else emitVertex(mesh, id++, i, j + 1, k, 1, -1);
        }
      if (j == 0)
        for (int64_t w = 0; w < words; ++w)
          for (uint64_t m = p[w]; m; m &= m - 1) emitVertex(mesh, id++, w * 64 + std::countr_zero(m) - 1, 0, k, 1, -1);
      for (int64_t w = 0; w < words; ++w)
        for (uint64_t m = p[w] ^ pz[w]; m; m &= m - 1) {
          const int64_t i = w * 64 + std::countr_zero(m) - 1;
          if (bitAt(p, i + 1)) emitVertex(mesh, id++, i, j, k, 2, +1);
          else emitVertex(mesh, id++, i, j, k + 1, 2, -1);
        }
      if (k == 0)
        for (int64_t w = 0; w < words; ++w)
          for (uint64_t m = p[w]; m; m &= m - 1) emitVertex(mesh, id++, w * 64 + std::countr_zero(m) - 1, j, 0, 2, -1);
    }
  }
};

}  // namespace af::seg::detail

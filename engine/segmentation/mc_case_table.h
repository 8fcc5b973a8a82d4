// The marching-cubes case table, generated at start-up from one rule instead of typed in, so
// that it is topologically consistent by construction (the classic 256-case table built by
// rotation and complement is not: complementary cases resolve an ambiguous face differently
// on the two cubes that share it, which leaves holes).
//
// Rule. A cube's surface is the union of closed loops chained from per-face segments. A face's
// segments depend only on that face's four corners (and, on an ambiguous face, one decider bit
// computed from those four values), so the two cubes sharing a face always cut it the same way:
// the surface is watertight. Each loop is triangulated without a diagonal between two vertices
// on the same cube face, so every interior edge belongs to one cube only: the surface is
// manifold, and each edge is used once in each direction. A few loops of the ambiguous
// combinations (e.g. a 9-vertex loop) admit no such triangulation; they are fanned around an
// extra vertex at the mean of the loop's vertices (edge id 12 + n for the cube's n-th centre).
//
// Numbering. Corner c = dx + 2 dy + 4 dz. Edges 0-3 run along x at (dy, dz) = (e & 1, e >> 1),
// 4-7 along y at (dx, dz), 8-11 along z at (dx, dy). Face f = 2 * axis + side. A case index is
// config * 64 + joinBits, where joinBits has bit f set when the ambiguous face f joins its two
// inside corners (bilinear saddle at or above the iso-value); bits of unambiguous faces are 0.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace af::seg::detail {

constexpr int kMaxCaseTriangles = 16;
constexpr int kMaxCaseCentres = 2;
constexpr int kCentreEdge = 12;  // edge ids >= 12 name a loop centre

struct McCase {
  uint8_t triangleCount = 0;
  uint8_t centreCount = 0;
  std::array<uint16_t, kMaxCaseCentres> centreLoops{};  // bit e set: edge e is on the centre's loop
  std::array<uint8_t, 3 * kMaxCaseTriangles> edges{};  // triangles as cube edge ids, outward winding
};

struct McTable {
  std::array<uint8_t, 256> ambiguousFaces{};  // per config: bit f set when face f is ambiguous
  std::vector<McCase> cases;                  // 256 * 64 entries
  const McCase& at(int config, int joinBits) const { return cases[std::size_t(config) * 64 + std::size_t(joinBits)]; }
};

const McTable& mcTable();

// The four corners of face f in cyclic order (q0..q3); q0 and q2 are diagonal.
std::array<int, 4> faceCorners(int face);
// The two corners of edge e; the second is the first plus one step along the edge's axis e / 4.
std::array<int, 2> edgeCorners(int e);

}  // namespace af::seg::detail

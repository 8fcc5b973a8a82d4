#include "analysis/centreline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/distance_transform.h"
#include "analysis/piece_tracer.h"
#include "segmentation/parallel.h"

namespace af::analysis {

const char* nodeKindName(NodeKind kind) { return kind == NodeKind::Branch ? "branch" : "end"; }

double segmentLengthMm(const CentrelineSegment& s) {
  double len = 0.0;
  for (size_t i = 1; i < s.pointsMm.size(); ++i) len += glm::length(s.pointsMm[i] - s.pointsMm[i - 1]);
  return len;
}

Result<CentrelineGraph> extractCentrelines(const Volume& labels, const CentrelineOptions& o) {
  using detail::Grid;
  using detail::PieceTracer;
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

// TEASAR on one vessel piece, for extractCentrelines (centreline.h, steps 2-6): the
// shortest-path tree, the paths and their balls, the rescue of hidden branches
// (centreline_rescue.cpp) and the graph. Internal to the analysis module.
#pragma once

#include <cstdint>
#include <vector>

#include "analysis/centreline.h"
#include "analysis/nearest_voxel.h"

namespace af::analysis::detail {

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

  void trace(int32_t pieceId, const std::vector<int64_t>& voxels, CentrelineGraph& graph);

  Mat4 worldFromVoxel_{1.0};

 private:
  Vec3 position(int32_t l) const {  // voxel coordinates in the crop
    const int64_t v = vox_[size_t(l)];
    return Vec3(double(v % g_.dims.x), double(v / g_.dims.x % g_.dims.y), double(v / (g_.dims.x * g_.dims.y)));
  }
  Vec3 positionMm(int32_t l) const { return position(l) * g_.spacing; }
  double dtOf(int32_t l) const { return double(dt_[size_t(index_[size_t(vox_[size_t(l)])])]); }
  Vec3 world(int32_t l) const {
    const Vec3 p = position(l) + Vec3(double(g_.ox), double(g_.oy), double(g_.oz));
    return transformPoint(worldFromVoxel_, p);
  }

  template <typename Visit>
  void forNeighbours(int64_t v, const Visit& visit) const {
    for (const Grid::Step& s : g_.steps) {  // the grid is padded: every neighbour exists
      const int32_t li = index_[size_t(v + s.offset)];
      if (li < 0 || piece_[size_t(li)] != id_) continue;
      visit(local_[size_t(li)], s.lengthMm);
    }
  }

  std::vector<int32_t> breadthFirst(int32_t from) const;
  void shortestPathTree(int32_t root);
  void invalidateAlong(const std::vector<int32_t>& path, bool near, bool remove = true);
  void invalidate(int32_t l, bool near, bool remove = true);
  void buildGraph(int32_t root, const std::vector<std::vector<int32_t>>& paths, CentrelineGraph& graph) const;

  // centreline_rescue.cpp
  // The path from voxel t along the shortest-path tree to the first skeleton voxel (t first, the
  // skeleton voxel last) and its length in mm.
  std::vector<int32_t> pathToSkeleton(int32_t t, double& lengthMm) const;
  void rescueHiddenBranches(const std::vector<int32_t>& targets, std::vector<std::vector<int32_t>>& paths);
  std::vector<int32_t> joinWhereVisible(const std::vector<int32_t>& path, const NearestVoxel& skeleton) const;
  int besideSkeleton(const std::vector<int32_t>& voxels, const NearestVoxel& skeleton) const;
  void addToIndex(NearestVoxel& index, int32_t l) const;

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
  std::vector<uint8_t> valid_, onSkeleton_;
  std::vector<uint8_t> near_;   // within dt + a voxel of a skeleton point (step 5's candidates are not)
};

}  // namespace af::analysis::detail

#include "segmentation/marching_cubes.h"

#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>

#include "segmentation/mc_case_table.h"
#include "segmentation/mc_grid.h"
#include "segmentation/parallel.h"

namespace af::seg {

namespace {

using detail::McGrid;

template <typename T>
Result<Mesh> extract(const Volume& volume, double isoValue, const IsoSurfaceOptions& options) {
  McGrid<T> grid(volume, isoValue, options.mask);
  const int threads = resolveThreads(options.threads);
  const int64_t nz = grid.nz;
  // Slices of rows per chunk: small enough to balance sparse vessels over two threads.
  const int64_t chunk = std::max<int64_t>(1, nz / (16 * threads));

  parallelChunks(nz, chunk, threads, [&](int64_t k0, int64_t k1) { grid.classifySlices(k0, k1); });
  parallelChunks(nz + 1, chunk, threads, [&](int64_t s0, int64_t s1) { grid.countSlices(s0, s1); });
  AF_ASSIGN(const auto totals, grid.prefixSums());

  Mesh mesh;
  mesh.positionsMm.resize(size_t(totals.vertices));
  if (options.computeNormals) mesh.normals.resize(size_t(totals.vertices));
  mesh.indices.resize(size_t(3 * totals.triangles));
  parallelChunks(nz + 1, chunk, threads, [&](int64_t s0, int64_t s1) { grid.fillSlices(s0, s1, mesh); });
  return mesh;
}

}  // namespace

Result<Mesh> extractIsoSurface(const Volume& volume, double isoValue, const IsoSurfaceOptions& options) {
  if (volume.voxelCount() <= 0 || volume.bytes().size() != size_t(volume.voxelCount()) * volume.voxelSize())
    return makeError(ErrorCode::InvalidArgument, "iso-surface: the volume is empty");
  if (!std::isfinite(isoValue))
    return makeError(ErrorCode::InvalidArgument, "iso-surface: the iso-value is not finite");
  if (options.mask) {
    if (options.mask->type() != VoxelType::UInt8 || !(options.mask->dims() == volume.dims()))
      return makeError(ErrorCode::InvalidArgument, "iso-surface: the mask must be uint8 on the volume's grid");
  }
  switch (volume.type()) {
    case VoxelType::UInt8: return extract<uint8_t>(volume, isoValue, options);
    case VoxelType::Int16: return extract<int16_t>(volume, isoValue, options);
    case VoxelType::UInt16: return extract<uint16_t>(volume, isoValue, options);
    case VoxelType::Float32: return extract<float>(volume, isoValue, options);
  }
  return makeError(ErrorCode::Unsupported, "iso-surface: unknown voxel type");
}

}  // namespace af::seg

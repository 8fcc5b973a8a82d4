#include "segmentation/mesh_smoothing.h"

#include <algorithm>

#include "segmentation/parallel.h"

namespace af::seg {

namespace {

// Unique neighbours of every vertex, compressed rows.
void vertexNeighbours(const Mesh& mesh, std::vector<uint32_t>& start, std::vector<uint32_t>& nbr) {
  const size_t nv = mesh.vertexCount();
  start.assign(nv + 1, 0);
  for (uint32_t v : mesh.indices) start[v + 1] += 2;
  for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  nbr.assign(start[nv], 0);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = mesh.indices[t + c];
      nbr[fill[v]++] = mesh.indices[t + (c + 1) % 3];
      nbr[fill[v]++] = mesh.indices[t + (c + 2) % 3];
    }
  // Sort and deduplicate each row in place, then compact.
  uint32_t write = 0;
  for (size_t v = 0; v < nv; ++v) {
    auto b = nbr.begin() + start[v], e = nbr.begin() + start[v + 1];
    std::sort(b, e);
    const auto u = std::unique(b, e);
    const uint32_t newStart = write;
    for (auto it = b; it != u; ++it) nbr[write++] = *it;
    start[v] = newStart;
  }
  start[nv] = write;
  nbr.resize(write);
}

}  // namespace

Status taubinSmooth(Mesh& mesh, const TaubinOptions& o) {
  if (o.iterations < 0) return makeError(ErrorCode::InvalidArgument, "smoothing: iterations must not be negative");
  if (!(o.lambda > 0.0 && o.lambda < 1.0) || !(o.mu < -o.lambda && o.mu > -1.0))
    return makeError(ErrorCode::InvalidArgument, "smoothing: need 0 < lambda < 1 and -1 < mu < -lambda");
  if (o.iterations == 0 || mesh.empty()) return {};
  std::vector<uint32_t> start, nbr;
  vertexNeighbours(mesh, start, nbr);
  const int64_t nv = int64_t(mesh.vertexCount());
  std::vector<Vec3> a(static_cast<size_t>(nv)), b(static_cast<size_t>(nv));
  for (int64_t i = 0; i < nv; ++i) a[size_t(i)] = Vec3(mesh.positionsMm[size_t(i)]);
  const int threads = resolveThreads(o.threads);
  auto step = [&](const std::vector<Vec3>& in, std::vector<Vec3>& out, double factor) {
    parallelChunks(nv, 16384, threads, [&](int64_t begin, int64_t end) {
      for (int64_t v = begin; v < end; ++v) {
        const uint32_t s = start[size_t(v)], e = start[size_t(v) + 1];
        const Vec3 p = in[size_t(v)];
        if (s == e) {
          out[size_t(v)] = p;
          continue;
        }
        Vec3 sum(0.0);
        for (uint32_t n = s; n < e; ++n) sum += in[nbr[n]];
        out[size_t(v)] = p + factor * (sum / double(e - s) - p);
      }
    });
  };
  for (int it = 0; it < o.iterations; ++it) {
    step(a, b, o.lambda);
    step(b, a, o.mu);
  }
  for (int64_t i = 0; i < nv; ++i) mesh.positionsMm[size_t(i)] = glm::vec3(a[size_t(i)]);
  if (mesh.hasNormals()) computeVertexNormals(mesh);
  return {};
}

}  // namespace af::seg

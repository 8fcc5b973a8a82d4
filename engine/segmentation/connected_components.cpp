#include "segmentation/connected_components.h"

#include <algorithm>
#include <string>

namespace af::seg {

Result<Connectivity> connectivityFromCount(int n) {
  if (n == 6) return Connectivity::Faces6;
  if (n == 18) return Connectivity::Edges18;
  if (n == 26) return Connectivity::Corners26;
  return makeError(ErrorCode::InvalidArgument, "connectivity " + std::to_string(n) + " is not 6, 18 or 26");
}

std::vector<std::array<int, 3>> neighbourOffsets(Connectivity connectivity) {
  std::vector<std::array<int, 3>> out;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int nonZero = (di != 0) + (dj != 0) + (dk != 0);
        if (nonZero == 0) continue;
        if (connectivity == Connectivity::Faces6 && nonZero > 1) continue;
        if (connectivity == Connectivity::Edges18 && nonZero > 2) continue;
        out.push_back({di, dj, dk});
      }
  return out;
}

int64_t ComponentLabels::largest() const {
  if (sizes.empty()) return 0;
  return int64_t(std::max_element(sizes.begin(), sizes.end()) - sizes.begin()) + 1;
}

namespace detail {

void floodFill(uint8_t* state, const Dims3& dims, Connectivity connectivity, uint8_t from, uint8_t mark,
               std::vector<uint32_t>& queue) {
  const auto offsets = neighbourOffsets(connectivity);
  const int64_t nx = dims.x, ny = dims.y, nz = dims.z, slice = nx * ny;
  std::vector<int64_t> linear;
  for (const auto& o : offsets) linear.push_back(o[0] + nx * (o[1] + ny * o[2]));
  for (size_t head = 0; head < queue.size(); ++head) {
    const int64_t idx = queue[head];
    const int64_t k = idx / slice, rem = idx - k * slice, j = rem / nx, i = rem - j * nx;
    if (i > 0 && j > 0 && k > 0 && i + 1 < nx && j + 1 < ny && k + 1 < nz) {
      for (int64_t d : linear)
        if (state[idx + d] == from) {
          state[idx + d] = mark;
          queue.push_back(uint32_t(idx + d));
        }
      continue;
    }
    for (size_t n = 0; n < offsets.size(); ++n) {
      const int64_t x = i + offsets[n][0], y = j + offsets[n][1], z = k + offsets[n][2];
      if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) continue;
      const int64_t m = idx + linear[n];
      if (state[m] == from) {
        state[m] = mark;
        queue.push_back(uint32_t(m));
      }
    }
  }
}

}  // namespace detail

Result<ComponentLabels> connectedComponents(const Volume& mask, Connectivity connectivity) {
  if (mask.type() != VoxelType::UInt8 || mask.voxelCount() <= 0)
    return makeError(ErrorCode::InvalidArgument, "connected components: the mask must be a non-empty uint8 volume");
  const int64_t n = mask.voxelCount();
  std::vector<uint8_t> state(static_cast<size_t>(n));
  const uint8_t* m = mask.data<uint8_t>();
  for (int64_t i = 0; i < n; ++i) state[size_t(i)] = m[i] != 0;
  ComponentLabels out;
  out.labelOf.assign(size_t(n), 0);
  std::vector<uint32_t> queue;
  for (int64_t i = 0; i < n; ++i) {
    if (state[size_t(i)] != 1) continue;
    state[size_t(i)] = 2;
    queue.assign(1, uint32_t(i));
    detail::floodFill(state.data(), mask.dims(), connectivity, 1, 2, queue);
    const uint32_t label = uint32_t(out.sizes.size() + 1);
    for (uint32_t v : queue) out.labelOf[v] = label;
    out.sizes.push_back(int64_t(queue.size()));
  }
  return out;
}

}  // namespace af::seg

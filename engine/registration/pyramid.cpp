#include "registration/pyramid.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <type_traits>

namespace af::registration {

namespace {
template <typename T>
void averageBlocks(const Volume& in, Volume& out, int threads) {
  const Dims3& di = in.dims();
  const Dims3& d = out.dims();
  const T* src = in.data<T>();
  T* dst = out.data<T>();
  const int64_t fx = di.x > 1 ? 2 : 1, fy = di.y > 1 ? 2 : 1, fz = di.z > 1 ? 2 : 1;
  auto work = [&](int t) {
    for (int64_t k = t; k < d.z; k += threads)
      for (int64_t j = 0; j < d.y; ++j)
        for (int64_t i = 0; i < d.x; ++i) {
          double sum = 0.0;
          int n = 0;
          for (int64_t c = k * fz; c < std::min(k * fz + fz, di.z); ++c)
            for (int64_t b = j * fy; b < std::min(j * fy + fy, di.y); ++b)
              for (int64_t a = i * fx; a < std::min(i * fx + fx, di.x); ++a) {
                sum += double(src[in.index(a, b, c)]);
                ++n;
              }
          const double mean = sum / n;
          if constexpr (std::is_floating_point_v<T>) dst[out.index(i, j, k)] = T(mean);
          else dst[out.index(i, j, k)] = T(std::floor(mean + 0.5));
        }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
}
}  // namespace

Result<Volume> downsampleByTwo(const Volume& in) {
  const Dims3& di = in.dims();
  const Dims3 d{(di.x + 1) / 2, (di.y + 1) / 2, (di.z + 1) / 2};
  // Coarse voxel c covers fine voxels 2c and 2c + 1, centred at 2c + 0.5 (axes of one voxel
  // stay as they are).
  Mat4 fineFromCoarse(1.0);
  for (int a = 0; a < 3; ++a) {
    if (di[a] > 1) {
      fineFromCoarse[a][a] = 2.0;
      fineFromCoarse[3][a] = 0.5;
    }
  }
  AF_ASSIGN(Volume out, Volume::create(d, in.type(), in.worldFromVoxel() * fineFromCoarse, in.rescaleSlope(),
                                       in.rescaleIntercept()));
  const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  switch (in.type()) {
    case VoxelType::UInt8: averageBlocks<uint8_t>(in, out, threads); break;
    case VoxelType::Int16: averageBlocks<int16_t>(in, out, threads); break;
    case VoxelType::UInt16: averageBlocks<uint16_t>(in, out, threads); break;
    case VoxelType::Float32: averageBlocks<float>(in, out, threads); break;
  }
  return out;
}

Result<std::vector<Volume>> buildPyramid(const Volume& volume, int levelCount) {
  std::vector<Volume> levels;
  levels.push_back(volume);
  for (int l = 1; l < levelCount; ++l) {
    AF_ASSIGN(Volume next, downsampleByTwo(levels.back()));
    levels.push_back(std::move(next));
  }
  return levels;
}

int automaticLevelCount(const Dims3& fixedDims, const Dims3& movingDims, int minVoxelsPerAxis, int maxLevels) {
  int64_t smallest = std::min({fixedDims.x, fixedDims.y, fixedDims.z, movingDims.x, movingDims.y, movingDims.z});
  int levels = 1;
  while (levels < maxLevels && smallest / 2 >= minVoxelsPerAxis) {
    smallest /= 2;
    ++levels;
  }
  return levels;
}

}  // namespace af::registration

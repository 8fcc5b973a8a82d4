#include "support/sampling_mask.h"

namespace af::test {

Volume ballMask(const Volume& v, const Vec3& centreVoxel, double radiusVoxels, int scatterModulus) {
  Volume m = Volume::create(v.dims(), VoxelType::UInt8, v.worldFromVoxel()).value();
  const Dims3& d = v.dims();
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i) {
        const Vec3 offset = Vec3(double(i), double(j), double(k)) - centreVoxel;
        const bool scattered = (i * 7 + j * 13 + k * 29) % scatterModulus == 0;
        if (glm::dot(offset, offset) <= radiusVoxels * radiusVoxels || scattered) m.setStored(m.index(i, j, k), 1.0);
      }
  return m;
}

}  // namespace af::test

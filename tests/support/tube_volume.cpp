#include "support/tube_volume.h"

#include <cmath>

namespace af::test {

Volume makeTubeVolume(const TubeSpec& t) {
  const double half = t.radiusMm + t.marginMm;
  const int nx = int(std::ceil(t.lengthMm / t.spacingMm)) + 1, ny = int(std::ceil(2.0 * half / t.spacingMm)) + 1;
  const Vec3 origin(-0.5 * (nx - 1) * t.spacingMm, -0.5 * (ny - 1) * t.spacingMm, -0.5 * (ny - 1) * t.spacingMm);
  Volume v = Volume::create({nx, ny, ny}, VoxelType::Float32,
                            Volume::axisAlignedWorldFromVoxel(Vec3(t.spacingMm), origin))
                 .value();
  float* data = v.data<float>();
  for (int k = 0; k < ny; ++k)
    for (int j = 0; j < ny; ++j) {
      const double y = origin.y + j * t.spacingMm, z = origin.z + k * t.spacingMm;
      const double r = std::hypot(y, z);
      const float value = float(t.contrast * 0.5 * std::erfc((r - t.radiusMm) / (std::sqrt(2.0) * t.sigmaMm)));
      for (int i = 0; i < nx; ++i) data[v.index(i, j, k)] = value;
    }
  return v;
}

}  // namespace af::test

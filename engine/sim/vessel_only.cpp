#include "sim/vessel_only.h"

#include <algorithm>
#include <cmath>

namespace af::sim {

Result<Volume> vesselOnlyVolume(const Phantom& ph, double fovMm) {
  if (ph.kind != PhantomKind::Angio || ph.vesselMask.voxelCount() != ph.volume.voxelCount())
    return makeError(ErrorCode::InvalidArgument, "a vessel-only volume needs an angio phantom with its vessel mask");
  if (!(fovMm > 0.0)) return makeError(ErrorCode::InvalidArgument, "the field of view must be positive");
  const Volume& v = ph.volume;
  const Dims3& d = v.dims();
  Vec3 sum(0.0);
  int64_t count = 0;
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i)
        if (ph.vesselMask.storedAt(v.index(i, j, k)) != 0.0) {
          sum += Vec3(double(i), double(j), double(k));
          ++count;
        }
  if (count == 0) return makeError(ErrorCode::InvalidArgument, "the phantom shows no vessel");
  const Vec3 centre = sum / double(count);
  const Vec3 spacing = v.spacingMm();
  int64_t lo[3], n[3];
  const int64_t dims[3] = {d.x, d.y, d.z};
  for (int a = 0; a < 3; ++a) {
    n[a] = std::clamp<int64_t>(int64_t(std::lround(fovMm / spacing[a])), 4, dims[a]);
    lo[a] = std::clamp<int64_t>(int64_t(std::lround(centre[a] - 0.5 * double(n[a] - 1))), 0, dims[a] - n[a]);
  }
  const Mat4 worldFromVoxel = v.worldFromVoxel() * glm::translate(Mat4(1.0), Vec3(double(lo[0]), double(lo[1]), double(lo[2])));
  AF_ASSIGN(Volume out, Volume::create({n[0], n[1], n[2]}, v.type(), worldFromVoxel, v.rescaleSlope(), v.rescaleIntercept()));
  const double zeroStored = (0.0 - v.rescaleIntercept()) / v.rescaleSlope();
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i) {
        const int64_t si = i + lo[0], sj = j + lo[1], sk = k + lo[2];
        bool nearVessel = false;
        for (int64_t c = std::max<int64_t>(0, sk - 1); c <= std::min(d.z - 1, sk + 1) && !nearVessel; ++c)
          for (int64_t b = std::max<int64_t>(0, sj - 1); b <= std::min(d.y - 1, sj + 1) && !nearVessel; ++b)
            for (int64_t a = std::max<int64_t>(0, si - 1); a <= std::min(d.x - 1, si + 1) && !nearVessel; ++a)
              nearVessel = ph.vesselMask.storedAt(v.index(a, b, c)) != 0.0;
        out.setStored(out.index(i, j, k), nearVessel ? v.storedAt(v.index(si, sj, sk)) : zeroStored);
      }
  return out;
}

}  // namespace af::sim

#include "core/perspective_projection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "core/sampling.h"

namespace af {

Status validatePerspectiveProjection(const PerspectiveProjection& p) {
  if (p.width < 1 || p.height < 1 || p.width > 16384 || p.height > 16384)
    return makeError(ErrorCode::InvalidArgument, "detector size must be 1..16384 pixels per side");
  if (!std::isfinite(p.stepMm) || p.stepMm <= 1e-4)
    return makeError(ErrorCode::InvalidArgument, "DRR step must be a finite number of mm above 1e-4");
  if (!allFinite(p.sourceMm) || !allFinite(p.pixelOriginMm) || !allFinite(p.duMm) || !allFinite(p.dvMm))
    return makeError(ErrorCode::InvalidArgument, "projection geometry has NaN or inf");
  // Finite in double is not enough: the kernel computes in 32-bit floats, where a source at
  // 1e299 mm (a pose with SID 1e300) is inf and every line integral NaN. 1e7 mm keeps a float's
  // step at 1 mm or finer.
  const auto maxAbs = [](const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); };
  const double far = std::max({maxAbs(p.sourceMm), maxAbs(p.pixelOriginMm), maxAbs(p.duMm) * p.width,
                               maxAbs(p.dvMm) * p.height});
  if (!(far <= kMaxProjectionDistanceMm)) {
    char text[64];
    std::snprintf(text, sizeof text, "%.6g", far);
    return makeError(ErrorCode::InvalidArgument, std::string("projection geometry reaches ") + text +
                                                     " mm from the origin along an axis; the DRR computes in 32-bit floats and "
                                                     "takes at most 1e7 mm (source, detector and its extent)");
  }
  if (glm::length(glm::cross(p.duMm, p.dvMm)) <= 0.0)
    return makeError(ErrorCode::InvalidArgument, "detector axes are degenerate");
  return {};
}

Image referenceLineIntegrals(const Volume& volume, const PerspectiveProjection& p, const AttenuationMap& att) {
  Image image(p.width, p.height);
  const Mat4& voxelFromWorld = volume.voxelFromWorld();
  const Dims3& d = volume.dims();
  const Vec3 lo(-0.5), hi(double(d.x) - 0.5, double(d.y) - 0.5, double(d.z) - 0.5);
  const Vec3 sourceVoxel = transformPoint(voxelFromWorld, p.sourceMm);

  auto rows = [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < p.width; ++x) {
        const Vec3 pixelMm = p.pixelOriginMm + double(x) * p.duMm + double(y) * p.dvMm;
        const Vec3 rayMm = pixelMm - p.sourceMm;  // t in [0, 1] from source to pixel
        const Vec3 rayVoxel = transformVector(voxelFromWorld, rayMm);
        double t0, t1, sum = 0.0;
        if (intersectBox(sourceVoxel, rayVoxel, lo, hi, t0, t1)) {
          t0 = std::max(t0, 0.0);
          t1 = std::min(t1, 1.0);
          const double lengthMm = (t1 - t0) * glm::length(rayMm);
          if (lengthMm > 0.0) {
            const int64_t n = std::max<int64_t>(1, int64_t(std::ceil(lengthMm / p.stepMm)));
            const double dt = (t1 - t0) / double(n);
            for (int64_t k = 0; k < n; ++k) {
              const double v = sampleTrilinear(volume, sourceVoxel + (t0 + (double(k) + 0.5) * dt) * rayVoxel);
              sum += std::max(0.0, att.muPerValue * v + att.muOffset);
            }
            sum *= lengthMm / double(n);
          }
        }
        image.at(x, y) = float(sum);
      }
  };
  const int threads = std::max(1u, std::min(16u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(rows, p.height * t / threads, p.height * (t + 1) / threads);
  for (auto& th : pool) th.join();
  return image;
}

}  // namespace af

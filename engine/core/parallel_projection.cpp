#include "core/parallel_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "core/sampling.h"

namespace af {

Result<ParallelProjection> makeParallelProjection(const Volume& volume, const Vec3& viewDirection,
                                                  const Vec3& upHint, int width, int height,
                                                  double stepMm) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    return makeError(ErrorCode::InvalidArgument, "projection size " + std::to_string(width) + " x " +
                                                     std::to_string(height) + " must be 1..16384");
  if (!std::isfinite(stepMm) || stepMm <= 0.0)
    return makeError(ErrorCode::InvalidArgument, "projection step must be a positive number of mm");
  const double len = glm::length(viewDirection);
  if (!allFinite(viewDirection) || !(len > 1e-12))
    return makeError(ErrorCode::InvalidArgument, "projection direction must be a finite non-zero vector");
  const Vec3 d = viewDirection / len;
  Vec3 up = allFinite(upHint) ? upHint : Vec3(0, 0, 1);
  if (glm::length(glm::cross(d, up)) < 1e-6 * std::max(glm::length(up), 1e-300))
    up = std::abs(d.z) < 0.9 ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
  const Vec3 right = glm::normalize(glm::cross(d, up));
  const Vec3 trueUp = glm::cross(right, d);

  Vec3 lo, hi;
  volume.worldBounds(lo, hi);
  const Vec3 centre = volume.centerWorld();
  const double radius = 0.5 * glm::length(hi - lo);
  const double pixelMm = 2.0 * radius / double(std::max(width, height));

  ParallelProjection p;
  p.width = width;
  p.height = height;
  p.duMm = right * pixelMm;
  p.dvMm = -trueUp * pixelMm;
  p.stepMm = d * stepMm;
  p.originMm = centre - d * radius - p.duMm * (0.5 * (width - 1)) - p.dvMm * (0.5 * (height - 1));
  p.missValue = volume.valueRange().min;
  return p;
}

bool sampleRange(const Dims3& dims, const Vec3& o, const Vec3& s, int64_t& kFirst, int64_t& kLast) {
  double t0, t1;
  const Vec3 lo(-0.5), hi(double(dims.x) - 0.5, double(dims.y) - 0.5, double(dims.z) - 0.5);
  if (!intersectBox(o, s, lo, hi, t0, t1)) return false;
  kFirst = int64_t(std::ceil(std::max(t0, 0.0)));
  kLast = int64_t(std::floor(t1));
  return kFirst <= kLast;
}

Image referenceProjection(const Volume& volume, const ParallelProjection& p, ProjectionMode mode) {
  Image image(p.width, p.height);
  const Mat4& voxelFromWorld = volume.voxelFromWorld();
  const Vec3 o = transformPoint(voxelFromWorld, p.originMm);
  const Vec3 du = transformVector(voxelFromWorld, p.duMm);
  const Vec3 dv = transformVector(voxelFromWorld, p.dvMm);
  const Vec3 s = transformVector(voxelFromWorld, p.stepMm);

  auto rows = [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < p.width; ++x) {
        const Vec3 ray = o + double(x) * du + double(y) * dv;
        int64_t k0, k1;
        double result = p.missValue;
        if (sampleRange(volume.dims(), ray, s, k0, k1)) {
          double acc = mode == ProjectionMode::Maximum ? -std::numeric_limits<double>::infinity()
                     : mode == ProjectionMode::Minimum ? std::numeric_limits<double>::infinity()
                                                       : 0.0;
          for (int64_t k = k0; k <= k1; ++k) {
            const double v = sampleTrilinear(volume, ray + double(k) * s);
            if (mode == ProjectionMode::Maximum) acc = std::max(acc, v);
            else if (mode == ProjectionMode::Minimum) acc = std::min(acc, v);
            else acc += v;
          }
          result = mode == ProjectionMode::Mean ? acc / double(k1 - k0 + 1) : acc;
        }
        image.at(x, y) = float(result);
      }
  };
  const int threads = std::max(1u, std::min(16u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back(rows, p.height * t / threads, p.height * (t + 1) / threads);
  for (auto& th : pool) th.join();
  return image;
}

}  // namespace af

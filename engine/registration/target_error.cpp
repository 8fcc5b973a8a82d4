#include "registration/target_error.h"

#include <algorithm>

namespace af::registration {

std::vector<Vec3> targetPointsInFixed(const Volume& fixed, int n) {
  const Dims3& d = fixed.dims();
  std::vector<Vec3> points;
  for (int c = 0; c < n; ++c)
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        // Normalised position in [-1, 1] per axis, cell centres.
        const Vec3 u((a + 0.5) / n * 2.0 - 1.0, (b + 0.5) / n * 2.0 - 1.0, (c + 0.5) / n * 2.0 - 1.0);
        if (glm::dot(u, u) > 1.0) continue;
        const Vec3 voxel = (0.8 * u + 1.0) * 0.5 * Vec3(double(d.x - 1), double(d.y - 1), double(d.z - 1));
        points.push_back(transformPoint(fixed.worldFromVoxel(), voxel));
      }
  return points;
}

TargetError targetRegistrationError(const Mat4& estimate, const Mat4& truth, const std::vector<Vec3>& points) {
  TargetError e;
  for (const Vec3& p : points) {
    const double d = glm::length(transformPoint(estimate, p) - transformPoint(truth, p));
    e.meanMm += d;
    e.maxMm = std::max(e.maxMm, d);
  }
  e.points = int(points.size());
  if (e.points > 0) e.meanMm /= e.points;
  return e;
}

}  // namespace af::registration

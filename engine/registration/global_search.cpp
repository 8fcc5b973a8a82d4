#include "registration/global_search.h"

#include <algorithm>
#include <cmath>

namespace af::registration {

std::vector<Mat4> searchGrid(const Mat4& centre, const RigidParametrization& paramIn, double rotationDeg,
                             double translationMm) {
  RigidParametrization param = paramIn;
  param.base = centre;
  const double a = degToRad(0.6 * rotationDeg) * param.radiusMm;  // rotation parameters are mm at the radius
  const double b = 0.6 * translationMm;
  const Vec3 shifts[7] = {Vec3(0.0), Vec3(b, 0, 0), Vec3(-b, 0, 0), Vec3(0, b, 0), Vec3(0, -b, 0), Vec3(0, 0, b), Vec3(0, 0, -b)};
  std::vector<Mat4> poses;
  poses.reserve(27 * 7);
  for (const Vec3& t : shifts)
    for (int rz = -1; rz <= 1; ++rz)
      for (int ry = -1; ry <= 1; ++ry)
        for (int rx = -1; rx <= 1; ++rx) {
          RigidParameters p{rx * a, ry * a, rz * a, t.x, t.y, t.z};
          poses.push_back(param.movingFromFixed(p));
        }
  // The centre first: the identity update is (rx, ry, rz) = 0 with no shift.
  const size_t centreIndex = 13;
  std::swap(poses[0], poses[centreIndex]);
  return poses;
}

double poseDistanceMm(const Mat4& a, const Mat4& b, const std::vector<Vec3>& points) {
  if (points.empty()) return 0.0;
  double sum = 0.0;
  for (const Vec3& p : points) sum += glm::length(transformPoint(a, p) - transformPoint(b, p));
  return sum / double(points.size());
}

std::vector<SearchPose> bestDistinct(std::vector<SearchPose> poses, int count, double minDistanceMm,
                                     const std::vector<Vec3>& points) {
  std::stable_sort(poses.begin(), poses.end(), [](const SearchPose& x, const SearchPose& y) {
    if (x.valid != y.valid) return x.valid;
    return x.value > y.value;
  });
  std::vector<SearchPose> out;
  for (const SearchPose& p : poses) {
    if (int(out.size()) >= count || !p.valid) break;
    bool distinct = true;
    for (const SearchPose& q : out) distinct = distinct && poseDistanceMm(p.movingFromFixed, q.movingFromFixed, points) >= minDistanceMm;
    if (distinct) out.push_back(p);
  }
  return out;
}

bool beyondSearchRegion(const Mat4& result, const Mat4& centre, const Vec3& c, double rotationDeg, double translationMm) {
  const Mat4 update = glm::inverse(centre) * result;  // in the fixed world, like the grid's updates
  const double angle = rotationAngleDeg(update);
  const double shift = glm::length(transformPoint(update, c) - c);
  return angle > rotationDeg + 10.0 || shift > translationMm + 25.0;
}

}  // namespace af::registration

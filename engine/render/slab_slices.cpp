#include "render/slab_slices.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace af::render {

Status validateSlab(const Slab& slab) {
  if (!allFinite(slab.centerMm) || !allFinite(slab.normal))
    return makeError(ErrorCode::InvalidArgument, "slab centre and normal must be finite");
  if (!(glm::length(slab.normal) > 1e-9)) return makeError(ErrorCode::InvalidArgument, "slab normal must be non-zero");
  return checkRange(slab.thicknessMm, kSlabThicknessMmRange, "thickness_mm");
}

std::vector<HalfSpace> gridHalfSpaces(const Dims3& dims, const Mat4& fixedFromVoxel) {
  // Voxel coordinate a of a world point is row a of voxelFromFixed: -0.5 <= it <= n_a - 0.5.
  const Mat4 voxelFromFixed = glm::inverse(fixedFromVoxel);
  std::vector<HalfSpace> h;
  for (int a = 0; a < 3; ++a) {
    const Vec3 row(voxelFromFixed[0][a], voxelFromFixed[1][a], voxelFromFixed[2][a]);
    const double t = voxelFromFixed[3][a];
    const double len = glm::length(row);
    h.push_back({row / len, (double(dims[a]) - 0.5 - t) / len});
    h.push_back({-row / len, (0.5 + t) / len});
  }
  return h;
}

std::vector<HalfSpace> slabHalfSpaces(const Slab& slab) {
  const Vec3 n = glm::normalize(slab.normal);
  const double c = glm::dot(n, slab.centerMm), half = 0.5 * slab.thicknessMm;
  return {{n, c + half}, {-n, -(c - half)}};
}

std::vector<Vec3> clipPolygon(const std::vector<Vec3>& poly, const HalfSpace& h) {
  std::vector<Vec3> out;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = poly[i];
    const Vec3& b = poly[(i + 1) % n];
    const double da = glm::dot(h.normal, a) - h.offset, db = glm::dot(h.normal, b) - h.offset;
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

SliceGeometry buildSlabSlices(const std::vector<HalfSpace>& region, const Vec3& sourceMm, const Vec3& centralRay,
                              double spacingMm, double depthMinMm, double depthMaxMm) {
  const int k0 = int(std::ceil(depthMinMm / spacingMm)), k1 = int(std::floor(depthMaxMm / spacingMm));
  std::vector<double> depths;
  for (int k = k1; k >= k0; --k) depths.push_back(double(k) * spacingMm);  // back (far) to front (near)
  return buildSlicesAtDepths(region, sourceMm, centralRay, depths);
}

SliceGeometry buildSlicesAtDepths(const std::vector<HalfSpace>& region, const Vec3& sourceMm, const Vec3& centralRay,
                                  const std::vector<double>& depthsFarToNearMm) {
  SliceGeometry g;
  const Vec3 n = glm::normalize(centralRay);
  // An orthonormal basis of the slice planes.
  const Vec3 helper = std::abs(n.z) < 0.9 ? Vec3(0, 0, 1) : Vec3(1, 0, 0);
  const Vec3 a = glm::normalize(glm::cross(n, helper)), b = glm::cross(n, a);
  const double extent = 4000.0;  // larger than any region: the clip planes cut it down
  for (const double depth : depthsFarToNearMm) {
    ++g.candidateSlices;
    const Vec3 c = sourceMm + n * depth;
    std::vector<Vec3> poly = {c + extent * (a + b), c + extent * (-a + b), c + extent * (-a - b), c + extent * (a - b)};
    for (const HalfSpace& h : region) {
      poly = clipPolygon(poly, h);
      if (poly.size() < 3) break;
    }
    if (poly.size() < 3) {
      ++g.culledSlices;
      continue;
    }
    for (size_t i = 1; i + 1 < poly.size(); ++i) {
      g.trianglesMm.push_back(glm::vec3(poly[0]));
      g.trianglesMm.push_back(glm::vec3(poly[i]));
      g.trianglesMm.push_back(glm::vec3(poly[i + 1]));
    }
    g.sliceDepthsMm.push_back(depth);
  }
  return g;
}

}  // namespace af::render

#include "core/slab_reference.h"

#include <cmath>

#include "core/sampling.h"

namespace af {

std::vector<int> referenceSlabComposite(const SlabReferenceInput& in, const std::vector<double>& meshDepthMm,
                                        Image& layer) {
  std::vector<int> contributions(size_t(in.width) * in.height, 0);
  const Vec3 n = glm::normalize(in.centralRay);
  const Mat4 voxelFromFixed = in.volume->voxelFromWorld() * in.movingFromFixed;
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      const size_t i = size_t(y) * in.width + x;
      const Vec3 ray = in.pixelWorld(x, y) - in.sourceMm;
      const double cosine = glm::dot(ray, n) / glm::length(ray);
      const double dsMm = in.sliceSpacingMm / cosine;
      for (double depth : in.sliceDepthsMm) {  // back to front
        if (depth >= meshDepthMm[i]) continue;  // behind the mesh: depth test fails
        const Vec3 p = in.sourceMm + ray * (depth / glm::dot(ray, n));
        bool inside = true;
        for (const auto& h : in.halfSpaces) inside = inside && glm::dot(h.first, p) <= h.second;
        if (!inside) continue;
        const double value = sampleTrilinear(*in.volume, transformPoint(voxelFromFixed, p));
        std::array<double, 4> premultiplied;
        if (in.classifySegment) {
          const Vec3 back = p + ray * (dsMm / glm::length(ray));
          premultiplied = in.classifySegment(value, sampleTrilinear(*in.volume, transformPoint(voxelFromFixed, back)), dsMm);
        } else {
          const std::array<double, 4> c = in.classify(value);
          const double a = -std::expm1(-c[3] * dsMm);
          premultiplied = {c[0] * a, c[1] * a, c[2] * a, a};
        }
        const double alpha = premultiplied[3];
        if (!(alpha > 0.0)) continue;
        for (int k = 0; k < 3; ++k) layer.at(x, y, k) = float(premultiplied[size_t(k)] + (1.0 - alpha) * layer.at(x, y, k));
        layer.at(x, y, 3) = float(alpha + (1.0 - alpha) * layer.at(x, y, 3));
        ++contributions[i];
      }
    }
  return contributions;
}

}  // namespace af

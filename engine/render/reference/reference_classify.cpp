#include "render/reference/reference_classify.h"

#include <algorithm>

#include "render/volume/transfer_tables.h"

namespace af::render::reference {

Segment integrateSegment(const TransferFunction& tf, double frontValue, double backValue, double lengthMm,
                         int substeps) {
  Segment s;
  if (frontValue == backValue || substeps <= 1) {
    // Homogeneous: colour rgb (1 - exp(-tau D)), the midpoint rule's limit and its exact value.
    const auto e = evaluateTransferFunction(tf, 0.5 * (frontValue + backValue));
    s.opticalDepth = e[3] * lengthMm;
    const double alpha = opacityOf(s.opticalDepth);
    for (size_t c = 0; c < 3; ++c) s.premultipliedRgb[c] = e[c] * alpha;
    return s;
  }
  const double dt = lengthMm / double(substeps);
  for (int m = 0; m < substeps; ++m) {
    const double value = frontValue + (backValue - frontValue) * (double(m) + 0.5) / double(substeps);
    const auto e = evaluateTransferFunction(tf, value);
    if (!(e[3] > 0.0)) continue;
    // Weight of this sub-step: what is left of the segment in front of it times its opacity.
    const double w = std::exp(-s.opticalDepth) * opacityOf(e[3] * dt);
    for (size_t c = 0; c < 3; ++c) s.premultipliedRgb[c] += w * e[c];
    s.opticalDepth += e[3] * dt;
  }
  return s;
}

std::array<double, 3> blinnPhong(const std::array<double, 3>& rgb, const Vec3& gradientWorld, const Vec3& viewDir,
                                 const ShadingParams& shade) {
  const double len = glm::length(gradientWorld);
  if (!(len >= shade.minGradientPerMm) || len == 0.0) return rgb;
  const Vec3 n = -gradientWorld / len;
  const double c = std::abs(glm::dot(n, -viewDir));
  const double lit = shade.ambient + shade.diffuse * c, highlight = shade.specular * std::pow(c, shade.shininess);
  return {rgb[0] * lit + highlight, rgb[1] * lit + highlight, rgb[2] * lit + highlight};
}

std::array<double, 3> depthShade(const std::array<double, 3>& rgb, double tMm, double strength, double nearMm,
                                 double farMm) {
  const double f = 1.0 - strength * std::clamp((tMm - nearMm) / (farMm - nearMm), 0.0, 1.0);
  return {rgb[0] * f, rgb[1] * f, rgb[2] * f};
}

}  // namespace af::render::reference

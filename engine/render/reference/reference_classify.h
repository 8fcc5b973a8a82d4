// Classification and shading of the CPU reference (render/volume/render_settings.h, "Modes: Dvr"
// and "Shading"), in double and from the exact transfer function, never from a GPU table.
#pragma once

#include <array>
#include <cmath>

#include "core/math.h"
#include "render/transfer_function.h"
#include "render/volume/render_settings.h"

namespace af::render::reference {

// 1 - exp(-x) without the cancellation of the subtraction for thin, faint samples.
inline double opacityOf(double opticalDepth) { return -std::expm1(-opticalDepth); }

// A ray segment's emission-absorption integral: colour premultiplied by its opacity, and its
// optical depth (the opacity is opacityOf(opticalDepth); the transmittance exp(-opticalDepth)
// is kept exact this way, where 1 - alpha would cancel).
struct Segment {
  std::array<double, 3> premultipliedRgb{0.0, 0.0, 0.0};
  double opticalDepth = 0.0;
};

// The segment of length lengthMm whose value runs linearly from frontValue to backValue,
// integrated front to back by the midpoint rule over `substeps` sub-steps of the exact
// piecewise-linear transfer function (the pre-integration integral, not its table). A constant
// segment is integrated in closed form.
Segment integrateSegment(const TransferFunction& tf, double frontValue, double backValue, double lengthMm,
                         int substeps);

// Blinn-Phong with a headlight (light = half vector = -viewDir), two-sided: with
// c = |n . l|, n = -gradient / |gradient|, rgb (ambient + diffuse c) + specular c^shininess.
// A gradient below minGradientPerMm (or zero) leaves rgb unshaded.
std::array<double, 3> blinnPhong(const std::array<double, 3>& rgb, const Vec3& gradientWorld, const Vec3& viewDir,
                                 const ShadingParams& shade);

// rgb (1 - strength clamp((t - near) / (far - near), 0, 1)).
std::array<double, 3> depthShade(const std::array<double, 3>& rgb, double tMm, double strength, double nearMm,
                                 double farMm);

}  // namespace af::render::reference

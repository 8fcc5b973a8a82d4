// Two-dimensional transfer functions: classification by the value and the gradient magnitude of
// a sample together (Kniss, Kindlmann and Hansen's widgets; Levoy's boundary classification), so
// that a boundary between two materials can be shown without the material whose value lies
// between them, which no 1-D function and no separable value x gradient-factor function can do.
//
// A widget is a region of the (value, |gradient| per mm) plane with a colour and an extinction:
//   box       value in [v0, v1] and |g| in [g0, g1], each edge optionally ramped linearly over a
//             width (value_ramp, gradient_ramp) inside the range:
//             tau = tau_w ramp(v; v0, v1, rv) ramp(|g|; g0, g1, rg),
//             ramp(x; a, b, r) = clamp(min(x - a, b - x) / r, 0, 1), or the indicator of [a, b]
//             when r = 0;
//   triangle  Levoy's iso-value contour: centred on the value vc, its half width growing in
//             proportion to the gradient, w(g) = halfWidth g / g1, for |g| in [g0, g1]:
//             tau = tau_w max(0, 1 - |v - vc| / w(g)) (zero where w(g) = 0). High gradients (a
//             boundary crossing vc) are shown over a wide value range, low ones (a homogeneous
//             region near vc) over a narrow one or not at all.
// Widgets add as emission-absorption media do: the extinctions sum, and the colour is the
// extinction-weighted mean, tau = sum tau_i, tau rgb = sum tau_i rgb_i. Together with the 1-D
// function (render/transfer_function.h, optionally times the gradient factor of
// render/volume/render_settings.h) the sample's medium is the sum of both.
//
// JSON (a TF file's or preset's "widgets" key, tf_presets.h): [{"kind": "box", "value": [v0, v1],
// "gradient_per_mm": [g0, g1], "value_ramp": rv, "gradient_ramp": rg, "rgb": [r, g, b],
// "extinction_per_mm": tau}, {"kind": "triangle", "value": vc, "half_width": w,
// "gradient_per_mm": [g0, g1], "rgb", "extinction_per_mm"}]; ramps default to 0, unknown keys
// are errors. Values are physical (rescaled) units, gradients physical units per mm.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/result.h"

namespace af::render {

enum class WidgetKind { Box, Triangle };

struct TransferWidget {
  WidgetKind kind = WidgetKind::Box;
  double valueLow = 0.0, valueHigh = 1.0;  // box: its value range
  double valueCentre = 0.5, halfWidth = 0.5;  // triangle: centre and half width at gradientHigh
  double gradientLow = 0.0, gradientHigh = 1.0;  // per mm
  double valueRamp = 0.0, gradientRamp = 0.0;    // box edges
  std::array<double, 3> rgb{1, 1, 1};
  double extinctionPerMm = 1.0;

  static TransferWidget box(double valueLow, double valueHigh, double gradientLow, double gradientHigh, double valueRamp,
                            double gradientRamp, const std::array<double, 3>& rgb, double extinctionPerMm);
  static TransferWidget triangle(double valueCentre, double halfWidth, double gradientLow, double gradientHigh,
                                 const std::array<double, 3>& rgb, double extinctionPerMm);

  // The value interval outside which the widget is zero.
  double supportLow() const { return kind == WidgetKind::Box ? valueLow : valueCentre - halfWidth; }
  double supportHigh() const { return kind == WidgetKind::Box ? valueHigh : valueCentre + halfWidth; }
  // tau of this widget at (value, gradient magnitude), exact.
  double extinction(double value, double gradientPerMm) const;
};

class TransferWidgets {
 public:
  static constexpr int kMaxWidgets = 64;
  // Table resolution: value columns x gradient rows (RGBA32F, 2 MiB).
  static constexpr int kTableValues = 512, kTableGradients = 256;

  TransferWidgets() = default;  // none: a 1-D transfer function
  // Each widget: finite numbers, value and gradient ranges increasing (gradients >= 0), ramps in
  // [0, half the range], half width > 0, rgb in [0, 1], extinction in [0, 100] per mm.
  static Result<TransferWidgets> create(std::vector<TransferWidget> widgets);
  static Result<TransferWidgets> fromJson(const nlohmann::json& json, const std::string& what);
  nlohmann::json toJson() const;

  bool empty() const { return widgets_.empty(); }
  const std::vector<TransferWidget>& widgets() const { return widgets_; }
  // The table's domain: the union of the widgets' value supports, and |g| in [0, gradientMax].
  double valueMin() const { return valueMin_; }
  double valueMax() const { return valueMax_; }
  double gradientMax() const { return gradientMax_; }

  // Premultiplied (tau r, tau g, tau b, tau) at (value, |gradient|), exact: what the CPU
  // reference classifies with.
  std::array<double, 4> evaluate(double value, double gradientPerMm) const;
  // The same at kTableValues x kTableGradients points, row-major by gradient (row j at
  // |g| = gradientMax j / (rows - 1), column i at value valueMin + i (valueMax - valueMin) /
  // (columns - 1)), rounded to float: the GPU's table.
  std::vector<float> table() const;
  // The table's bilinear interpolation at (value, |g|), zero outside its domain: what
  // shaders/volume/classify.glsl widgetLookup computes.
  std::array<double, 4> interpolateTable(const std::vector<float>& table, double value, double gradientPerMm) const;

 private:
  std::vector<TransferWidget> widgets_;
  double valueMin_ = 0.0, valueMax_ = 1.0, gradientMax_ = 1.0;
};

}  // namespace af::render

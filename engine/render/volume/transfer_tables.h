// The tables the GPU classifies with, derived from a transfer function (DESIGN.md, "Volume
// rendering model") in double and rounded to float once: the 1-D table (rgb, tau) of
// AF_TF_TABLE_SIZE entries, its visibility prefix for the empty-space grid, and the gradient
// factors of a 2-D function. The exact function itself (evaluateTransferFunction) is what the
// CPU reference classifies with.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/transfer_function.h"
#include "render/transfer_widgets.h"
#include "render/volume/render_settings.h"

namespace af::render {

// (r, g, b, tau) of the piecewise-linear function at a physical value (constant beyond the ends).
std::array<double, 4> evaluateTransferFunction(const TransferFunction& tf, double value);

// Entry i holds the function at valueMin + i (valueMax - valueMin) / (entries - 1); RGBA order.
std::vector<float> transferTable(const TransferFunction& tf, int entries);
// The table's linear interpolation at tf coordinate u = (value - min) / (max - min), clamped:
// what shaders/volume/classify.glsl tableLookup computes.
std::array<double, 4> interpolateTable(const std::vector<float>& table, double u);

// prefix[i] = number of entries j <= i whose tau is positive. The table is linear between
// entries, so the function is positive somewhere on the coordinate range [a, b] exactly when an
// entry in [floor(a (n-1)), ceil(b (n-1))] is: one subtraction per brick on the GPU.
std::vector<uint32_t> visibilityPrefix(const std::vector<float>& table);
// The 1-D function the GPU classifies with when there are widgets: the same function (constant
// beyond its ends), its range widened to hold every widget's value support plus a margin of 1/16
// of the widgets' range on each side, so that values beyond the table's ends (which clamp to its
// end entries) lie beyond every widget's reach and the visibility below can leave them hidden.
// The function itself is unchanged: points are added only beyond its ends, with the end values.
TransferFunction coveringWidgets(const TransferFunction& tf, const TransferWidgets& widgets);

// The same with a 2-D function's widgets (render/transfer_widgets.h) added, on the 1-D table's
// value axis over [tf.valueMin(), tf.valueMax()]: entry i (value v_i, entry spacing d1) counts as
// visible also when [v_i - d1 - d2, v_i + d1 + d2] meets a widget's value support, d2 being the
// widget table's column spacing over which its bilinear filter spreads a support (so a brick
// whose range meets a support always sees a marked entry), and an end entry when a support
// reaches beyond that end (values beyond the range clamp to the end entries).
std::vector<uint32_t> visibilityPrefix(const std::vector<float>& table, const TransferFunction& tf,
                                       const TransferWidgets& widgets);
bool anyVisible(const std::vector<uint32_t>& prefix, double uLow, double uHigh);

// Factor table of the gradient opacity points over |gradient| in [0, gradientMax], entries
// spaced evenly; gradientMax = the last point's gradient (beyond it the factor is constant).
std::vector<float> gradientFactorTable(const std::vector<GradientOpacityPoint>& points, int entries,
                                       double& gradientMax);

}  // namespace af::render

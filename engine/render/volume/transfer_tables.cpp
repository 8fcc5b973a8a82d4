#include "render/volume/transfer_tables.h"

#include <algorithm>
#include <cmath>

namespace af::render {

std::array<double, 4> evaluateTransferFunction(const TransferFunction& tf, double value) {
  const auto& p = tf.points();
  auto pack = [](const TransferPoint& q) {
    return std::array<double, 4>{q.rgb[0], q.rgb[1], q.rgb[2], q.extinctionPerMm};
  };
  if (!(value > p.front().value)) return pack(p.front());
  if (value >= p.back().value) return pack(p.back());
  const auto hi = std::upper_bound(p.begin(), p.end(), value, [](double v, const TransferPoint& q) { return v < q.value; });
  const TransferPoint& b = *hi;
  const TransferPoint& a = *(hi - 1);
  const double w = (value - a.value) / (b.value - a.value);
  const std::array<double, 4> ca = pack(a), cb = pack(b);
  std::array<double, 4> out{};
  for (size_t c = 0; c < 4; ++c) out[c] = ca[c] + w * (cb[c] - ca[c]);
  return out;
}

std::vector<float> transferTable(const TransferFunction& tf, int entries) {
  std::vector<float> table(size_t(entries) * 4);
  const double lo = tf.valueMin(), range = tf.valueMax() - tf.valueMin();
  for (int i = 0; i < entries; ++i) {
    const auto c = evaluateTransferFunction(tf, lo + range * double(i) / double(entries - 1));
    for (size_t k = 0; k < 4; ++k) table[size_t(i) * 4 + k] = float(c[k]);
  }
  return table;
}

std::array<double, 4> interpolateTable(const std::vector<float>& table, double u) {
  const int n = int(table.size() / 4);
  const double x = std::clamp(u, 0.0, 1.0) * double(n - 1);
  const int i0 = std::min(int(x), n - 1), i1 = std::min(i0 + 1, n - 1);
  const double f = x - double(i0);
  std::array<double, 4> out{};
  for (size_t k = 0; k < 4; ++k)
    out[k] = (1.0 - f) * table[size_t(i0) * 4 + k] + f * table[size_t(i1) * 4 + k];
  return out;
}

std::vector<uint32_t> visibilityPrefix(const std::vector<float>& table) {
  const size_t n = table.size() / 4;
  std::vector<uint32_t> prefix(n);
  uint32_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    if (table[i * 4 + 3] > 0.0f) ++count;
    prefix[i] = count;
  }
  return prefix;
}

TransferFunction coveringWidgets(const TransferFunction& tf, const TransferWidgets& widgets) {
  if (widgets.empty()) return tf;
  const double margin = (widgets.valueMax() - widgets.valueMin()) / 16.0;
  std::vector<TransferPoint> points = tf.points();
  if (widgets.valueMin() - margin < points.front().value) {
    TransferPoint first = points.front();
    first.value = widgets.valueMin() - margin;
    points.insert(points.begin(), first);
  }
  if (widgets.valueMax() + margin > points.back().value) {
    TransferPoint last = points.back();
    last.value = widgets.valueMax() + margin;
    points.push_back(last);
  }
  return TransferFunction::create(std::move(points)).value();  // still sorted, values finite
}

std::vector<uint32_t> visibilityPrefix(const std::vector<float>& table, const TransferFunction& tf,
                                       const TransferWidgets& widgets) {
  std::vector<float> marked = table;
  const size_t n = table.size() / 4;
  const double lo = tf.valueMin(), hi = tf.valueMax(), d1 = (hi - lo) / double(n - 1);
  const double d2 = widgets.empty() ? 0.0 : (widgets.valueMax() - widgets.valueMin()) / double(TransferWidgets::kTableValues - 1);
  const double reach = d1 + d2;
  for (const TransferWidget& w : widgets.widgets()) {
    if (!(w.extinctionPerMm > 0.0)) continue;
    const double a = w.supportLow() - reach, b = w.supportHigh() + reach;
    if (b < lo || a > hi) {
      marked[(b < lo ? 0 : n - 1) * 4 + 3] = 1.0f;
      continue;
    }
    const size_t first = size_t(std::clamp(std::floor((a - lo) / d1), 0.0, double(n - 1)));
    const size_t last = size_t(std::clamp(std::ceil((b - lo) / d1), 0.0, double(n - 1)));
    for (size_t i = first; i <= last; ++i) marked[i * 4 + 3] = 1.0f;
  }
  return visibilityPrefix(marked);
}

bool anyVisible(const std::vector<uint32_t>& prefix, double uLow, double uHigh) {
  const int n = int(prefix.size());
  // One entry of slack per side, as shaders/volume/brick_visibility.comp (float rounding).
  const int a = std::clamp(int(std::floor(std::clamp(uLow, 0.0, 1.0) * (n - 1))) - 1, 0, n - 1);
  const int b = std::clamp(int(std::ceil(std::clamp(uHigh, 0.0, 1.0) * (n - 1))) + 1, 0, n - 1);
  return prefix[size_t(b)] - (a > 0 ? prefix[size_t(a - 1)] : 0u) > 0u;
}

std::vector<float> gradientFactorTable(const std::vector<GradientOpacityPoint>& points, int entries,
                                       double& gradientMax) {
  gradientMax = points.empty() ? 1.0 : std::max(points.back().gradientPerMm, 1e-12);
  std::vector<float> table(size_t(entries) * 4, 1.0f);
  for (int i = 0; i < entries; ++i) {
    const float f = float(gradientOpacityFactor(points, gradientMax * double(i) / double(entries - 1)));
    for (size_t k = 0; k < 4; ++k) table[size_t(i) * 4 + k] = f;
  }
  return table;
}

}  // namespace af::render

#include "render/preintegration.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace af::render {

PreintegrationTable PreintegrationTable::build(const TransferFunction& tf, double segmentMm, int steps) {
  return build(tf.table(), segmentMm, steps, kSize);
}

PreintegrationTable PreintegrationTable::build(const std::vector<float>& point, double segmentMm, int steps, int n) {
  PreintegrationTable t;
  t.segmentMm_ = segmentMm;
  t.size_ = n;
  t.table_.assign(size_t(n) * n * 4, 0.0f);
  const int entries = int(point.size() / 4);
  // The point table is linear between entries: evaluate it at a fractional index.
  auto at = [&](double index, int c) {
    const double i = std::clamp(index, 0.0, double(entries - 1));
    const int i0 = std::min(int(i), entries - 2);
    const double f = i - i0;
    return (1.0 - f) * point[size_t(i0) * 4 + c] + f * point[size_t(i0 + 1) * 4 + c];
  };
  const double toPoint = double(entries - 1) / double(n - 1);
  const double dt = segmentMm / steps;
  auto rows = [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b)      // back sample index
      for (int f = 0; f < n; ++f) {    // front sample index
        // Front to back along the segment, midpoint rule per sub-step.
        double r = 0, g = 0, bl = 0, a = 0;
        for (int k = 0; k < steps; ++k) {
          const double s = (f + (b - f) * (k + 0.5) / steps) * toPoint;
          const double alpha = -std::expm1(-at(s, 3) * dt);
          const double w = (1.0 - a) * alpha;
          r += w * at(s, 0);
          g += w * at(s, 1);
          bl += w * at(s, 2);
          a += w;
        }
        float* out = &t.table_[(size_t(b) * n + f) * 4];
        out[0] = float(r);
        out[1] = float(g);
        out[2] = float(bl);
        out[3] = float(a);
      }
  };
  const int threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(rows, n * i / threads, n * (i + 1) / threads);
  for (auto& th : pool) th.join();
  return t;
}

std::array<double, 4> PreintegrationTable::lookup(double frontValue, double backValue, double dsMm,
                                                  const TransferFunction& tf) const {
  const int n = size_;
  auto index = [&](double v) {
    return std::clamp((v - tf.valueMin()) / (tf.valueMax() - tf.valueMin()), 0.0, 1.0) * (n - 1.0);
  };
  const double x = index(frontValue), y = index(backValue);
  const int x0 = std::min(int(x), n - 1), y0 = std::min(int(y), n - 1);
  const int x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
  const double fx = x - x0, fy = y - y0;
  std::array<double, 4> c{};
  for (int k = 0; k < 4; ++k) {
    auto v = [&](int xi, int yi) { return double(table_[(size_t(yi) * n + xi) * 4 + k]); };
    c[size_t(k)] = (1 - fy) * ((1 - fx) * v(x0, y0) + fx * v(x1, y0)) + fy * ((1 - fx) * v(x0, y1) + fx * v(x1, y1));
  }
  const double alpha = c[3];
  if (alpha <= 0.0) return {0, 0, 0, 0};
  const double corrected = -std::expm1(std::log1p(-std::min(alpha, 1.0 - 1e-12)) * dsMm / segmentMm_);
  const double scale = corrected / alpha;
  return {c[0] * scale, c[1] * scale, c[2] * scale, corrected};
}

}  // namespace af::render

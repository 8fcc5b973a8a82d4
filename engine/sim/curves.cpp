#include "sim/curves.h"

#include <algorithm>
#include <cmath>

namespace af::sim {

namespace {
// Dense evaluation: a chord error of L^2 / (8 R) stays far below a micrometre at this density.
constexpr int kDenseStepsPerSpan = 64;
}  // namespace

double polylineLengthMm(const std::vector<Vec3>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += glm::length(points[i] - points[i - 1]);
  return length;
}

std::vector<Vec3> resamplePolyline(const std::vector<Vec3>& dense, double stepMm) {
  if (dense.size() < 2) return dense;
  const double total = polylineLengthMm(dense);
  const size_t n = std::max<size_t>(2, size_t(std::ceil(total / stepMm)) + 1);
  const double step = total / double(n - 1);
  std::vector<Vec3> out;
  out.reserve(n);
  out.push_back(dense.front());
  size_t seg = 0;
  double segStart = 0.0;  // arc length at dense[seg]
  for (size_t k = 1; k + 1 < n; ++k) {
    const double target = step * double(k);
    while (seg + 1 < dense.size() - 1 && segStart + glm::length(dense[seg + 1] - dense[seg]) < target) {
      segStart += glm::length(dense[seg + 1] - dense[seg]);
      ++seg;
    }
    const double segLen = glm::length(dense[seg + 1] - dense[seg]);
    const double t = segLen > 0.0 ? std::clamp((target - segStart) / segLen, 0.0, 1.0) : 0.0;
    out.push_back(dense[seg] + t * (dense[seg + 1] - dense[seg]));
  }
  out.push_back(dense.back());
  return out;
}

std::vector<Vec3> sampleCubicBezier(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3,
                                    double stepMm) {
  std::vector<Vec3> dense;
  dense.reserve(kDenseStepsPerSpan * 4 + 1);
  const int steps = kDenseStepsPerSpan * 4;
  for (int i = 0; i <= steps; ++i) {
    const double t = double(i) / steps, s = 1.0 - t;
    dense.push_back(s * s * s * p0 + 3.0 * s * s * t * p1 + 3.0 * s * t * t * p2 + t * t * t * p3);
  }
  dense.front() = p0;
  dense.back() = p3;
  return resamplePolyline(dense, stepMm);
}

std::vector<Vec3> sampleCatmullRom(const std::vector<Vec3>& c, double stepMm) {
  if (c.size() < 2) return c;
  std::vector<Vec3> dense;
  dense.reserve((c.size() - 1) * kDenseStepsPerSpan + 1);
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    const Vec3 p1 = c[i], p2 = c[i + 1];
    const Vec3 p0 = i > 0 ? c[i - 1] : 2.0 * p1 - p2;
    const Vec3 p3 = i + 2 < c.size() ? c[i + 2] : 2.0 * p2 - p1;
    for (int s = 0; s < kDenseStepsPerSpan; ++s) {
      const double t = double(s) / kDenseStepsPerSpan, t2 = t * t, t3 = t2 * t;
      dense.push_back(0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                             (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3));
    }
  }
  dense.push_back(c.back());
  return resamplePolyline(dense, stepMm);
}

}  // namespace af::sim

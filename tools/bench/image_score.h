// Scoring shared by the rendering benchmarks: PSNR and RMSE of 8-bit RGB as written to PNG, the
// RGB of an RGBA image, and interpolated percentiles.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/image.h"
#include "core/image_resample.h"

namespace af::bench {

struct Score {
  double psnrDb = 0.0, rmse = 0.0;
};

// 8-bit RGB as written to PNG: round(255 clamp(v)).
inline Score score(const Image& rgba, const Image& reference) {
  double sum = 0.0;
  size_t n = 0;
  for (int y = 0; y < rgba.height; ++y)
    for (int x = 0; x < rgba.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double a = std::round(255.0 * std::clamp(double(rgba.at(x, y, c)), 0.0, 1.0));
        const double b = std::round(255.0 * std::clamp(double(reference.at(x, y, c)), 0.0, 1.0));
        sum += (a - b) * (a - b);
        ++n;
      }
  Score s;
  s.rmse = std::sqrt(sum / double(n));
  s.psnrDb = s.rmse > 0.0 ? 20.0 * std::log10(255.0 / s.rmse) : 99.0;  // 99: identical
  return s;
}

inline Image rgbOf(const Image& rgba) { return firstChannels(rgba, 3); }

inline double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v[i];
}

}  // namespace af::bench

#include "render/reference/reference_upscale.h"

#include <algorithm>
#include <cmath>

namespace af::render::reference {

double keysCubic(double x) {
  x = std::abs(x);
  if (x < 1.0) return (1.5 * x - 2.5) * x * x + 1.0;
  if (x < 2.0) return ((-0.5 * x + 2.5) * x - 4.0) * x + 2.0;
  return 0.0;
}

Image upscaleBicubic(const Image& src, int width, int height) {
  Image out(width, height, src.channels);
  auto at = [&](int x, int y, int c) {
    return double(src.at(std::clamp(x, 0, src.width - 1), std::clamp(y, 0, src.height - 1), c));
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double px = (x + 0.5) * src.width / width - 0.5, py = (y + 0.5) * src.height / height - 0.5;
      const int bx = int(std::floor(px)), by = int(std::floor(py));
      const double fx = px - bx, fy = py - by;
      for (int c = 0; c < src.channels; ++c) {
        double sum = 0.0;
        for (int j = -1; j <= 2; ++j)
          for (int i = -1; i <= 2; ++i) sum += keysCubic(i - fx) * keysCubic(j - fy) * at(bx + i, by + j, c);
        const double a = at(bx, by, c), b = at(bx + 1, by, c), d = at(bx, by + 1, c), e = at(bx + 1, by + 1, c);
        out.at(x, y, c) = float(std::clamp(sum, std::min({a, b, d, e}), std::max({a, b, d, e})));
      }
    }
  return out;
}

}  // namespace af::render::reference

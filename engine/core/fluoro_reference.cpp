#include "core/fluoro_reference.h"

#include <algorithm>
#include <cstdlib>

namespace af {

void referenceTemporalFilter(const Image& raw, double a, std::vector<double>& state) {
  if (state.size() != raw.pixels.size()) {
    state.assign(raw.pixels.begin(), raw.pixels.end());
    return;
  }
  for (size_t i = 0; i < state.size(); ++i) state[i] = a * double(raw.pixels[i]) + (1.0 - a) * state[i];
}

Image referenceUnsharp(const std::vector<double>& state, int w, int h, double amount) {
  Image out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double blur = 0.0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = std::clamp(x + dx, 0, w - 1), qy = std::clamp(y + dy, 0, h - 1);
          blur += double((2 - std::abs(dx)) * (2 - std::abs(dy))) / 16.0 * state[size_t(qy) * w + qx];
        }
      const double s = state[size_t(y) * w + x];
      out.at(x, y) = float(std::clamp(s + amount * (s - blur), 0.0, 1.0));
    }
  return out;
}

Image referenceRegionBlend(const Image& layer, const std::vector<uint8_t>& stencil, const Image& raw,
                           const Image& processed, const FluoroBlendSettings& s) {
  Image out(raw.width, raw.height, 3);
  for (int y = 0; y < raw.height; ++y)
    for (int x = 0; x < raw.width; ++x) {
      const size_t i = size_t(y) * raw.width + x;
      const int region = std::min<int>(stencil[i], 2);
      const RegionBlend& r = s.regions[size_t(region)];
      const double f = r.useProcessed ? processed.pixels[i] : raw.pixels[i];
      for (int c = 0; c < 3; ++c)
        out.at(x, y, c) = float(std::clamp(r.layerWeight * layer.at(x, y, c) + r.fluoroWeight * f * s.tint[size_t(c)], 0.0, 1.0));
    }
  return out;
}

}  // namespace af

// Image: a 2-D grid of float values (detector images, projections), row-major, row 0 at top.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace af {

struct Image {
  int width = 0, height = 0, channels = 1;
  std::vector<float> pixels;  // width * height * channels, row-major, interleaved channels

  Image() = default;
  Image(int w, int h, int c = 1) : width(w), height(h), channels(c), pixels(size_t(w) * h * c, 0.0f) {}
  float& at(int x, int y, int c = 0) { return pixels[(size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c = 0) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

}  // namespace af

#include "core/image_resample.h"

#include <algorithm>
#include <cmath>

namespace af {

Image downsampleBox(const Image& in, int f) {
  Image out(in.width / f, in.height / f, in.channels);
  const float norm = 1.0f / float(f * f);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < in.channels; ++c) {
        float sum = 0.0f;
        for (int dy = 0; dy < f; ++dy)
          for (int dx = 0; dx < f; ++dx) sum += in.at(x * f + dx, y * f + dy, c);
        out.at(x, y, c) = sum * norm;
      }
  return out;
}

Image upsampleBilinear(const Image& in, int w, int h) {
  Image out(w, h, in.channels);
  const double sx = double(in.width) / w, sy = double(in.height) / h;
  for (int y = 0; y < h; ++y) {
    const double fy = std::clamp((y + 0.5) * sy - 0.5, 0.0, double(in.height - 1));
    const int y0 = int(fy), y1 = std::min(y0 + 1, in.height - 1);
    const float ty = float(fy - y0);
    for (int x = 0; x < w; ++x) {
      const double fx = std::clamp((x + 0.5) * sx - 0.5, 0.0, double(in.width - 1));
      const int x0 = int(fx), x1 = std::min(x0 + 1, in.width - 1);
      const float tx = float(fx - x0);
      for (int c = 0; c < in.channels; ++c) {
        const float top = in.at(x0, y0, c) * (1 - tx) + in.at(x1, y0, c) * tx;
        const float bottom = in.at(x0, y1, c) * (1 - tx) + in.at(x1, y1, c) * tx;
        out.at(x, y, c) = top * (1 - ty) + bottom * ty;
      }
    }
  }
  return out;
}

Image luminance(const Image& image) {
  if (image.channels == 1) return image;
  Image grey(image.width, image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      grey.at(x, y) = 0.299f * image.at(x, y, 0) + 0.587f * image.at(x, y, 1) + 0.114f * image.at(x, y, 2);
  return grey;
}

Image firstChannels(const Image& image, int channels) {
  channels = std::min(channels, image.channels);
  Image out(image.width, image.height, channels);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < channels; ++c) out.at(x, y, c) = image.at(x, y, c);
  return out;
}

ImageDifference compareImages(const Image& a, const Image& b) {
  ImageDifference d;
  const size_t n = std::min(a.pixels.size(), b.pixels.size());
  double sum = 0.0, sq = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double e = std::abs(double(a.pixels[i]) - b.pixels[i]);
    sum += e;
    sq += e * e;
    d.maxAbs = std::max(d.maxAbs, e);
  }
  d.meanAbs = n ? sum / double(n) : 0.0;
  d.rms = n ? std::sqrt(sq / double(n)) : 0.0;
  d.psnrDb = d.rms > 0.0 ? 20.0 * std::log10(1.0 / d.rms) : 99.0;
  return d;
}

}  // namespace af

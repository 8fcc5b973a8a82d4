#include "motion/image_gradients.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace af::motion {

Image blockAverage(const Image& image, int factor) {
  if (factor < 1 || image.width % factor || image.height % factor || image.channels != 1)
    throw std::invalid_argument("blockAverage: the image must be one channel and a multiple of the factor");
  Image out(image.width / factor, image.height / factor);
  const double norm = 1.0 / double(factor * factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      double sum = 0.0;
      for (int j = 0; j < factor; ++j)
        for (int i = 0; i < factor; ++i) sum += image.at(x * factor + i, y * factor + j);
      out.at(x, y) = float(sum * norm);
    }
  return out;
}

std::vector<uint8_t> blockAll(const std::vector<uint8_t>& mask, int width, int height, int factor) {
  const int w = width / factor, h = height / factor;
  std::vector<uint8_t> out(size_t(w) * h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int j = 0; j < factor; ++j)
        for (int i = 0; i < factor; ++i)
          if (!mask[size_t(y * factor + j) * width + x * factor + i]) out[size_t(y) * w + x] = 0;
  return out;
}

namespace {

std::vector<double> gaussianKernel(double sigmaPx) {
  const int radius = std::max(1, int(std::ceil(3.0 * sigmaPx)));
  std::vector<double> k(size_t(2 * radius + 1));
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) sum += k[size_t(i + radius)] = std::exp(-0.5 * i * i / (sigmaPx * sigmaPx));
  for (double& v : k) v /= sum;
  return k;
}

}  // namespace

Image gaussianSmooth(const Image& image, double sigmaPx) {
  if (sigmaPx <= 0.0) return image;
  const std::vector<double> k = gaussianKernel(sigmaPx);
  const int r = int(k.size() / 2), w = image.width, h = image.height;
  std::vector<double> rows(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -r; i <= r; ++i) s += k[size_t(i + r)] * image.at(std::clamp(x + i, 0, w - 1), y);
      rows[size_t(y) * w + x] = s;
    }
  Image out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -r; i <= r; ++i) s += k[size_t(i + r)] * rows[size_t(std::clamp(y + i, 0, h - 1)) * w + x];
      out.at(x, y) = float(s);
    }
  return out;
}

Gradients centralGradients(const Image& image) {
  Gradients g;
  g.width = image.width;
  g.height = image.height;
  g.dx.assign(size_t(g.width) * g.height, 0.0);
  g.dy.assign(g.dx.size(), 0.0);
  for (int y = 1; y + 1 < g.height; ++y)
    for (int x = 1; x + 1 < g.width; ++x) {
      const size_t i = size_t(y) * g.width + x;
      g.dx[i] = 0.5 * (double(image.at(x + 1, y)) - image.at(x - 1, y));
      g.dy[i] = 0.5 * (double(image.at(x, y + 1)) - image.at(x, y - 1));
    }
  return g;
}

namespace {

double normalizedCrossCorrelation(const std::vector<double>& a, const std::vector<double>& b,
                                  const std::vector<uint8_t>& mask) {
  double n = 0, sa = 0, sb = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (mask.empty() || mask[i]) n += 1, sa += a[i], sb += b[i];
  if (n < 2) return 0.0;
  const double ma = sa / n, mb = sb / n;
  double saa = 0, sbb = 0, sab = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (mask.empty() || mask[i]) {
      const double da = a[i] - ma, db = b[i] - mb;
      saa += da * da, sbb += db * db, sab += da * db;
    }
  if (saa <= 0.0 || sbb <= 0.0) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

}  // namespace

double gradientCorrelation(const Gradients& a, const Gradients& b, const std::vector<uint8_t>& mask) {
  if (a.width != b.width || a.height != b.height || (!mask.empty() && mask.size() != a.dx.size()))
    throw std::invalid_argument("gradientCorrelation: the images differ in size");
  return 0.5 * (normalizedCrossCorrelation(a.dx, b.dx, mask) + normalizedCrossCorrelation(a.dy, b.dy, mask));
}

}  // namespace af::motion

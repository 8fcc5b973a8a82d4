#include "fluoro/quantum_noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/rng.h"

namespace af::fluoro {

namespace {

double windowed(double depthEstimate, const DisplayWindow& w) {
  return std::clamp(1.0 - (depthEstimate - w.depthLow) / (w.depthHigh - w.depthLow), 0.0, 1.0);
}

}  // namespace

Status validateDose(double photonsPerPixel) {
  return checkRange(photonsPerPixel, kDoseQuantaRange, "dose");
}

Status validateDisplayWindow(const DisplayWindow& w) {
  if (!std::isfinite(w.depthLow) || !std::isfinite(w.depthHigh) || !(w.depthHigh > w.depthLow))
    return makeError(ErrorCode::InvalidArgument, "display window needs finite depths with high > low");
  return {};
}

double samplePoissonCount(double mean, uint64_t bits, uint64_t bitsForGaussian) {
  if (!(mean > 0.0)) return 0.0;
  if (mean > kGaussianAboveMean) {
    const double z = sim::normalPairFromBits(bitsForGaussian).x;
    return std::max(0.0, std::nearbyint(mean + std::sqrt(mean) * z));
  }
  // Inversion: the smallest k with F(k) >= u. Below mean 20 the loop ends within ~50 steps;
  // the cap only guards u within rounding of 1.
  const double u = sim::unitHalfOpen(bits);
  double p = std::exp(-mean), cumulative = p;
  int k = 0;
  while (u >= cumulative && k < 200) {
    ++k;
    p *= mean / double(k);
    cumulative += p;
  }
  return double(k);
}

uint64_t frameNoiseKey(uint64_t seed, int frameIndex) {
  return sim::hashIndex(seed ^ 0x6a09e667f3bcc908ull, uint64_t(int64_t(frameIndex)));
}

Image expectedCounts(const Image& depth, double n0) {
  Image out(depth.width, depth.height);
  for (size_t i = 0; i < depth.pixels.size(); ++i) out.pixels[i] = float(n0 * std::exp(-std::max(0.0f, depth.pixels[i])));
  return out;
}

Image sampleCounts(const Image& depth, double n0, uint64_t seed, int frameIndex) {
  Image out(depth.width, depth.height);
  const uint64_t key = frameNoiseKey(seed, frameIndex);
  for (size_t i = 0; i < depth.pixels.size(); ++i) {
    const double mean = n0 * std::exp(-std::max(0.0, double(depth.pixels[i])));
    out.pixels[i] = float(samplePoissonCount(mean, sim::hashIndex(key, 2 * i), sim::hashIndex(key, 2 * i + 1)));
  }
  return out;
}

Image displayFromCounts(const Image& counts, double n0, const DisplayWindow& w) {
  Image out(counts.width, counts.height);
  // Half a quantum stands in for a zero count, so a dark pixel maps to a finite depth.
  for (size_t i = 0; i < counts.pixels.size(); ++i)
    out.pixels[i] = float(windowed(-std::log(std::max(0.5, double(counts.pixels[i])) / n0), w));
  return out;
}

Image displayFromDepth(const Image& depth, const DisplayWindow& w) {
  Image out(depth.width, depth.height);
  for (size_t i = 0; i < depth.pixels.size(); ++i) out.pixels[i] = float(windowed(depth.pixels[i], w));
  return out;
}

DisplayWindow displayWindowForDepth(const Image& depth, double lowPercentile, double highPercentile) {
  constexpr double kPatientDepth = 0.05;  // about 2.5 mm of water
  std::vector<float> values;
  values.reserve(depth.pixels.size());
  for (float v : depth.pixels)
    if (std::isfinite(v) && v > kPatientDepth) values.push_back(v);
  if (values.empty()) return {};
  auto at = [&](double q) {
    const size_t k = std::min(values.size() - 1, size_t(std::clamp(q, 0.0, 1.0) * double(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
    return double(values[k]);
  };
  const double low = at(lowPercentile), high = at(highPercentile);
  return high > low + 1e-3 ? DisplayWindow{low, high} : DisplayWindow{0.0, std::max(1.0, high)};
}

}  // namespace af::fluoro

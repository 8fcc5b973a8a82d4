// Quantum noise: Poisson statistics of flat fields (both the exact and the Gaussian branch),
// determinism per (seed, frame), and the display transform's direction and window.
#include <catch2/catch.hpp>

#include <cmath>

#include "fluoro/quantum_noise.h"

using namespace af;
using namespace af::fluoro;

namespace {

struct Moments {
  double mean = 0.0, variance = 0.0;
};
Moments moments(const Image& image) {
  Moments m;
  for (float v : image.pixels) m.mean += v;
  m.mean /= double(image.pixels.size());
  for (float v : image.pixels) m.variance += (v - m.mean) * (v - m.mean);
  m.variance /= double(image.pixels.size() - 1);
  return m;
}

Image flatDepth(int size, double depth) {
  Image image(size, size);
  for (float& v : image.pixels) v = float(depth);
  return image;
}

}  // namespace

TEST_CASE("flat-field counts have Poisson mean and variance (Gaussian branch)", "[fluoro][noise]") {
  // 65536 pixels: the sample variance's relative standard error is sqrt(2 / n) = 0.55%, so 3% is
  // a >5 sigma bound; the mean's is far smaller.
  for (double n0 : {1000.0, 50.0}) {
    const Moments m = moments(sampleCounts(flatDepth(256, 0.0), n0, 7, 3));
    INFO("N0 " << n0 << " mean " << m.mean << " variance " << m.variance);
    CHECK(m.mean == Approx(n0).epsilon(0.01));
    CHECK(m.variance == Approx(n0).epsilon(0.03));
  }
  // Attenuated: mean N0 exp(-d).
  const double expected = 4000.0 * std::exp(-2.5);
  const Moments m = moments(sampleCounts(flatDepth(256, 2.5), 4000.0, 7, 3));
  CHECK(m.mean == Approx(expected).epsilon(0.01));
  CHECK(m.variance == Approx(expected).epsilon(0.03));
}

TEST_CASE("low-count pixels follow the exact Poisson distribution", "[fluoro][noise]") {
  const double mean = 4.0;
  const Image counts = sampleCounts(flatDepth(256, std::log(1000.0 / mean)), 1000.0, 11, 0);
  const Moments m = moments(counts);
  CHECK(m.mean == Approx(mean).epsilon(0.02));
  CHECK(m.variance == Approx(mean).epsilon(0.03));
  // Histogram against the probability mass function for k = 0..8 (each bin within 5 sigma).
  std::vector<double> histogram(10, 0.0);
  for (float v : counts.pixels) {
    REQUIRE(v == std::floor(v));  // integer counts
    if (v < 10) histogram[size_t(v)] += 1.0;
  }
  const double n = double(counts.pixels.size());
  double p = std::exp(-mean);
  for (int k = 0; k < 9; ++k) {
    const double sigma = std::sqrt(n * p * (1.0 - p));
    INFO("k " << k << " observed " << histogram[size_t(k)] << " expected " << n * p);
    CHECK(std::abs(histogram[size_t(k)] - n * p) < 5.0 * sigma);
    p *= mean / double(k + 1);
  }
}

TEST_CASE("noise is deterministic per seed and frame and independent across them", "[fluoro][noise]") {
  const Image depth = flatDepth(64, 1.0);
  const Image a = sampleCounts(depth, 500.0, 5, 12), b = sampleCounts(depth, 500.0, 5, 12);
  CHECK(a.pixels == b.pixels);
  const Image otherFrame = sampleCounts(depth, 500.0, 5, 13), otherSeed = sampleCounts(depth, 500.0, 6, 12);
  // Independent draws: correlation near 0 (n = 4096, |r| < 5 / sqrt(n)).
  auto correlation = [](const Image& x, const Image& y) {
    const Moments mx = moments(x), my = moments(y);
    double c = 0.0;
    for (size_t i = 0; i < x.pixels.size(); ++i) c += (x.pixels[i] - mx.mean) * (y.pixels[i] - my.mean);
    return c / double(x.pixels.size() - 1) / std::sqrt(mx.variance * my.variance);
  };
  CHECK(std::abs(correlation(a, otherFrame)) < 5.0 / 64.0);
  CHECK(std::abs(correlation(a, otherSeed)) < 5.0 / 64.0);
  CHECK(frameNoiseKey(1, 0) != frameNoiseKey(1, 1));
  CHECK(frameNoiseKey(1, 0) != frameNoiseKey(2, 0));
}

TEST_CASE("display is bright for low attenuation and windowed to [0, 1]", "[fluoro][noise][display]") {
  Image depth(4, 1);
  depth.pixels = {0.0f, 1.0f, 3.0f, 9.0f};
  const DisplayWindow window{0.0, 4.0};
  const Image noiseFree = displayFromCounts(expectedCounts(depth, 1e4), 1e4, window);
  CHECK(noiseFree.pixels[0] == Approx(1.0));
  CHECK(noiseFree.pixels[1] == Approx(0.75).margin(1e-5));
  CHECK(noiseFree.pixels[2] == Approx(0.25).margin(1e-5));
  CHECK(noiseFree.pixels[3] == 0.0f);  // clamped
  const Image direct = displayFromDepth(depth, window);
  for (int i = 0; i < 4; ++i) CHECK(direct.pixels[size_t(i)] == Approx(noiseFree.pixels[size_t(i)]).margin(1e-5));
  // Zero counts stay finite (half a quantum), and a window from a depth image spans it.
  Image zero(1, 1);
  CHECK(std::isfinite(displayFromCounts(zero, 100.0, window).pixels[0]));
  // Auto window: percentiles of the pixels behind the patient, air (depth 0) excluded.
  Image ramp(101, 1);
  for (int i = 0; i < 101; ++i) ramp.pixels[size_t(i)] = i < 50 ? 0.0f : float(1.0 + (i - 50) / 50.0);
  const DisplayWindow autoWindow = displayWindowForDepth(ramp, 0.0, 1.0);
  CHECK(autoWindow.depthLow == Approx(1.0));
  CHECK(autoWindow.depthHigh == Approx(2.0));
  CHECK(displayWindowForDepth(flatDepth(10, 0.0)).depthHigh > 0.0);  // all air: still a valid window
  CHECK_FALSE(validateDisplayWindow({1.0, 1.0}).ok());
  CHECK_FALSE(validateDose(0.0).ok());
  CHECK_FALSE(validateDose(std::nan("")).ok());
}

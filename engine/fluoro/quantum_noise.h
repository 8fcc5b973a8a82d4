// X-ray quantum noise and the display transform of a fluoroscopy frame.
//
// Counts. A detector pixel behind optical depth d receives on average N0 exp(-d) quanta, N0 the
// unattenuated quanta per pixel (the dose level: about 1e3-1e4 per 0.3 mm pixel for low-dose to
// regular fluoroscopy at the detector). The count is Poisson: sampled exactly (inversion of the
// cumulative distribution) below kGaussianAboveMean and by the Gaussian approximation
// round(lambda + sqrt(lambda) z) above it, where the two distributions differ by less than the
// frame-to-frame variation the tests can resolve (skewness 1/sqrt(lambda) < 0.23).
// Electronic noise, scatter and the detector's MTF are not modelled.
//
// Determinism. Every pixel's draw is a pure function of (seed, frame index, pixel index) via a
// counter-based hash (sim/rng.h): the same seed gives the same frame bit for bit, regardless of
// the order in which frames are rendered or how the work is split.
//
// Display. The monitor shows the log-transformed estimate of the optical depth, d^ = -ln(max(c,
// 0.5) / N0), windowed so that depthLow shows white and depthHigh black: bright = less
// attenuation (air and soft tissue light, bone and the wire dark), as on a fluoroscopy monitor.
#pragma once

#include <cstdint>

#include "core/image.h"
#include "core/result.h"
#include "core/input_range.h"

namespace af::fluoro {

constexpr double kGaussianAboveMean = 20.0;

struct DisplayWindow {
  double depthLow = 0.0;   // optical depth shown white (1)
  double depthHigh = 6.0;  // optical depth shown black (0)
};

// N0, unattenuated quanta per detector pixel (docs/INPUT_RANGES.md).
inline constexpr InputRange kDoseQuantaRange{1.0, 1e9, "quanta/px",
                                             "a clinical frame has about 1e2..1e4; the Poisson sampler needs >= 1"};
Status validateDose(double photonsPerPixel);
Status validateDisplayWindow(const DisplayWindow& window);

// One Poisson draw of the given mean from two independent 64-bit hashes.
double samplePoissonCount(double mean, uint64_t bits, uint64_t bitsForGaussian);

// The per-pixel stream key of (seed, frame index): distinct frames and seeds draw independently.
uint64_t frameNoiseKey(uint64_t seed, int frameIndex);

// Expected counts N0 exp(-depth) per pixel (no noise).
Image expectedCounts(const Image& depth, double photonsPerPixel);
// Poisson counts for the optical-depth image; depth < 0 is treated as 0.
Image sampleCounts(const Image& depth, double photonsPerPixel, uint64_t seed, int frameIndex);

// Display intensity in [0, 1] from counts (see the header comment).
Image displayFromCounts(const Image& counts, double photonsPerPixel, const DisplayWindow& window);
// The same for a noise-free optical depth (what `angiofuse drr` writes).
Image displayFromDepth(const Image& depth, const DisplayWindow& window);

// A window for a depth image: from its lowPercentile to its highPercentile value among the
// pixels behind the patient (depth > 0.05; unattenuated air burns out white as on a real
// monitor), so that the contrast inside the body is spread over the grey range and a few
// tangential rays through the skull do not compress the rest.
DisplayWindow displayWindowForDepth(const Image& depth, double lowPercentile = 0.02, double highPercentile = 0.995);

}  // namespace af::fluoro

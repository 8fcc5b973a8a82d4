// Resampling of detector images between the full and the reduced resolution used while the
// C-arm or slab moves (the zoom rendering of seed 002), and image comparison.
#pragma once

#include "core/image.h"

namespace af {

// Averages factor x factor blocks (the detector binning a reduced frame corresponds to).
Image downsampleBox(const Image& image, int factor);
// Bilinear interpolation to width x height, pixel centres aligned (clamp to edge).
Image upsampleBilinear(const Image& image, int width, int height);

// One-channel luma (Rec. 601 weights) of a colour image; a one-channel image is returned as is.
Image luminance(const Image& image);
// The first `channels` channels of every pixel (an RGBA render's RGB); at most image.channels.
Image firstChannels(const Image& image, int channels);

struct ImageDifference {
  double meanAbs = 0.0, rms = 0.0, maxAbs = 0.0;
  double psnrDb = 0.0;  // for values in [0, 1]
};
ImageDifference compareImages(const Image& a, const Image& b);

}  // namespace af

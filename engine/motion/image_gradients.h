// Image operations of the 2-D/3-D motion check: block averaging to the analysed resolution,
// Gaussian smoothing, central-difference gradients, and the gradient correlation of Penney et
// al. (1998): the mean of the normalized cross-correlations of the x and of the y gradient
// images. It is invariant to an affine change of intensity and insensitive to slowly varying
// differences (scatter, a different window), which is why 2-D/3-D registration uses it between a
// fluoroscopy frame and a DRR. All in double on the CPU; the images are small (64-256 px).
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"

namespace af::motion {

// Mean of each factor x factor block; width and height must be multiples of factor.
Image blockAverage(const Image& image, int factor);
// Logical AND of each factor x factor block of a 0/1 mask of the same layout.
std::vector<uint8_t> blockAll(const std::vector<uint8_t>& mask, int width, int height, int factor);

// Separable Gaussian with the border value repeated; sigmaPx <= 0 returns the image unchanged.
Image gaussianSmooth(const Image& image, double sigmaPx);

struct Gradients {
  int width = 0, height = 0;
  std::vector<double> dx, dy;  // per pixel, units of value per pixel; 0 on the one-pixel border
};
Gradients centralGradients(const Image& image);

// Gradient correlation in [-1, 1] over the pixels where mask != 0 (all when mask is empty); 0
// when either image has no gradient there. Sizes must match.
double gradientCorrelation(const Gradients& a, const Gradients& b, const std::vector<uint8_t>& mask = {});

}  // namespace af::motion

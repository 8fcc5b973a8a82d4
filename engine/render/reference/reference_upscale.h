// The CPU reference in double of zoom rendering's enlargement (shaders/volume/upscale.comp):
// bicubic convolution with Keys' kernel (a = -1/2), clamp-to-edge, each channel clamped to the
// range of the 2 x 2 nearest source pixels; destination pixel x at source (x + 1/2) sw / dw - 1/2.
#pragma once

#include "core/image.h"

namespace af::render::reference {

double keysCubic(double x);
Image upscaleBicubic(const Image& source, int width, int height);

}  // namespace af::render::reference

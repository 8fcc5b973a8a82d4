// The live view's status banner: a strip across the top of the frame in the state's colour
// with what is shown and why in black capitals ("LIVE ONLY - DEVICE LOST - RECOVERING"), drawn
// with a built-in 3 x 5 pixel font scaled to the strip, so every program that shows the frame
// (trace, viewer, saved PNGs) shows the same words without a font library. The strip covers the
// top min(h / 16, 48) rows (at least 7): the edge of the detector, not the anatomy at its centre.
#pragma once

#include <array>
#include <string>

#include "core/image.h"

namespace af::app {

using BannerColour = std::array<float, 3>;
inline constexpr BannerColour kBannerAmber{1.0f, 0.7f, 0.0f};  // live frames via the GPU, no 3-D layers
inline constexpr BannerColour kBannerRed{1.0f, 0.15f, 0.1f};   // live frames via the CPU, no device

// Rows the banner covers in an image of this height.
int statusBannerRows(int height);
// Draws the strip and the text, scaled down to fit the width (at the smallest scale, as much as
// fits; upper-cased; characters the font lacks are blanks). Needs 3 channels; other images are left alone.
void drawStatusBanner(Image& rgb, const std::string& text, const BannerColour& colour);

}  // namespace af::app

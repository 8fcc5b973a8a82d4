// 2-D image files through OpenCV (PNG/TIFF codecs are well tested there; no hand-written
// encoders). Writes go to a temporary file that is renamed into place under the rule of
// output_file.h, so a failed write never leaves a partial file that looks valid and a device,
// FIFO or folder at the path is never replaced.
#pragma once

#include <string>

#include "core/image.h"
#include "core/result.h"

namespace af::io {

struct PngWindow {
  double low = 0.0;   // value mapped to black
  double high = 1.0;  // value mapped to white
};

// Window covering the finite values of the image (min to max); a constant image maps to mid-grey.
PngWindow autoWindow(const Image& image);

// Writes a 1-channel image as 8- or 16-bit grey, or a 3/4-channel image (values 0..1) as RGB(A).
Status writePng(const Image& image, const std::string& path, PngWindow window, int bits = 8);

// Reads an 8- or 16-bit grey or colour PNG/TIFF as values in [0, 1] (grey: 1 channel).
Result<Image> readImage(const std::string& path);

}  // namespace af::io

// 2-D image files: PNG read through libpng (png_reader.h says why), TIFF read and PNG written
// through OpenCV (well-tested codecs; no hand-written encoders). Writes go to a temporary file
// that is renamed into place under the rule of output_file.h, so a failed write never leaves a
// partial file that looks valid and a device, FIFO or folder at the path is never replaced.
#pragma once

#include <cstdint>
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

// Bounds on an image file's size. PNG sizes are checked from the header, before any pixel
// buffer exists (a small file can claim 20000 x 20000 pixels); TIFF sizes after OpenCV decoded
// the file (it offers no header-only read).
struct ImageLimits {
  int maxWidthPx = 16384, maxHeightPx = 16384;
  int64_t maxPixels = int64_t(1) << 26;  // 8192 x 8192: 800 MB as RGB floats
  std::string reason;                    // where tighter bounds come from, for messages
};
Status checkImageSize(const std::string& path, int widthPx, int heightPx, const ImageLimits& limits);

// Reads an 8- or 16-bit grey or colour PNG/TIFF as values in [0, 1] (grey: 1 channel). A damaged
// PNG (a CRC or zlib checksum that does not match) is an error, not a warning.
Result<Image> readImage(const std::string& path, const ImageLimits& limits = {});

}  // namespace af::io

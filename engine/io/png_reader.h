// PNG files decoded through libpng itself rather than OpenCV's imread. libpng is what imread
// calls anyway, but imread (a) decodes the whole image before its caller sees the size, so a
// 778 KB file claiming 20000 x 20000 RGBA16 pixels cost 3.2 GB before the detector-size check,
// and (b) keeps libpng's default of turning "benign" errors into warnings, so a PNG whose zlib
// data checksum (Adler-32) fails loaded with a line on stderr only. Here the header is read and
// checked against the caller's limits before any pixel buffer exists, and every libpng error,
// benign ones and the CRC of every critical chunk included, refuses the file. Warnings about
// ancillary metadata (colour profiles, text) do not touch the pixels and are not printed.
// Internal to engine/io: callers use readImage() (image_io.h).
#pragma once

#include <string>

#include "core/image.h"
#include "core/result.h"
#include "io/image_io.h"

namespace af::io {

struct PngHeader {
  int widthPx = 0, heightPx = 0;
  int bitDepth = 0;      // per sample as stored: 1, 2, 4, 8 or 16
  bool colour = false;   // RGB, RGBA or palette (read as 3 channels); else grey (1 channel)
};

Result<PngHeader> readPngHeader(const std::string& path);
// Grey (alpha dropped) as 1 channel, colour and palette as 3 channels, values in [0, 1].
Result<Image> readPng(const std::string& path, const ImageLimits& limits);

}  // namespace af::io

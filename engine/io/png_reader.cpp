#include "io/png_reader.h"

#include <png.h>

#include <bit>
#include <csetjmp>
#include <cstdio>
#include <vector>

#include "core/read_faults.h"
#include "io/file_util.h"

namespace af::io {

namespace {

// The C resources of one decode. libpng reports errors by longjmp: every function below that
// calls libpng sets its own jump point first and creates no object with a destructor after it,
// so the jump never skips one.
struct PngSession {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char error[256] = {};
  PngSession() = default;
  PngSession(const PngSession&) = delete;
  PngSession& operator=(const PngSession&) = delete;
  ~PngSession() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (file) std::fclose(file);
  }
};

[[noreturn]] void onError(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngSession*>(png_get_error_ptr(png));
  std::snprintf(s->error, sizeof s->error, "%s", message ? message : "unknown libpng error");
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

bool readInfo(PngSession& s) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  // Benign errors (the IDAT stream's Adler-32 checked after the last row, extra compressed
  // data, ...) are warnings by default when reading: here they refuse the file.
  png_set_benign_errors(s.png, 0);
  png_init_io(s.png, s.file);
  png_read_info(s.png, s.info);
  return true;
}

// Expands everything to 8 or 16 bits per sample, grey or RGB without alpha.
bool configure(PngSession& s) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  const int type = png_get_color_type(s.png, s.info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);
  if (type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(s.png, s.info) < 8) png_set_expand_gray_1_2_4_to_8(s.png);
  if (type & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(s.png);
  if (png_get_bit_depth(s.png, s.info) == 16 && std::endian::native == std::endian::little) png_set_swap(s.png);
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  return true;
}

// Reads every row, then the chunks after the image data, so that their CRCs are checked too.
bool readRows(PngSession& s, png_bytep* rows) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_read_image(s.png, rows);
  png_read_end(s.png, nullptr);
  return true;
}

Error damaged(const std::string& path, const PngSession& s) {
  return makeError(ErrorCode::InvalidFile, "'" + path + "' is not a valid PNG (libpng: " + s.error + ")");
}

Status open(PngSession& s, const std::string& path) {
  AF_TRY(checkInputFile(path, "image"));
  AF_TRY(checkInjectedReadFault(path));
  s.file = std::fopen(path.c_str(), "rb");
  if (!s.file) return makeError(ErrorCode::IoError, "cannot open image '" + path + "'");
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, onError, onWarning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) return makeError(ErrorCode::IoError, "reading '" + path + "': libpng could not start");
  if (!readInfo(s)) return damaged(path, s);
  return {};
}

PngHeader headerOf(const PngSession& s) {
  PngHeader h;
  h.widthPx = int(png_get_image_width(s.png, s.info));  // libpng caps both at 2^31 - 1
  h.heightPx = int(png_get_image_height(s.png, s.info));
  h.bitDepth = png_get_bit_depth(s.png, s.info);
  h.colour = (png_get_color_type(s.png, s.info) & PNG_COLOR_MASK_COLOR) != 0;
  return h;
}

}  // namespace

Result<PngHeader> readPngHeader(const std::string& path) {
  PngSession s;
  AF_TRY(open(s, path));
  return headerOf(s);
}

Result<Image> readPng(const std::string& path, const ImageLimits& limits) {
  PngSession s;
  AF_TRY(open(s, path));
  const PngHeader h = headerOf(s);
  AF_TRY(checkImageSize(path, h.widthPx, h.heightPx, limits));
  if (!configure(s)) return damaged(path, s);
  const int channels = png_get_channels(s.png, s.info);
  const int depth = png_get_bit_depth(s.png, s.info);
  if ((channels != 1 && channels != 3) || (depth != 8 && depth != 16))
    return makeError(ErrorCode::Unsupported, "'" + path + "': PNG layout of " + std::to_string(channels) +
                                                 " channels at " + std::to_string(depth) + " bits is not read");
  const size_t rowBytes = png_get_rowbytes(s.png, s.info);
  std::vector<uint8_t> pixels(rowBytes * size_t(h.heightPx));
  std::vector<png_bytep> rows(size_t(h.heightPx));
  for (int y = 0; y < h.heightPx; ++y) rows[size_t(y)] = pixels.data() + size_t(y) * rowBytes;
  if (!readRows(s, rows.data())) return damaged(path, s);

  Image image(h.widthPx, h.heightPx, channels);
  const size_t samples = size_t(h.widthPx) * channels;
  for (int y = 0; y < h.heightPx; ++y) {
    const uint8_t* row = rows[size_t(y)];
    float* out = image.pixels.data() + size_t(y) * samples;
    if (depth == 8) {
      for (size_t i = 0; i < samples; ++i) out[i] = float(row[i] * (1.0 / 255.0));
    } else {
      const auto* row16 = reinterpret_cast<const uint16_t*>(row);
      for (size_t i = 0; i < samples; ++i) out[i] = float(row16[i] * (1.0 / 65535.0));
    }
  }
  return image;
}

}  // namespace af::io

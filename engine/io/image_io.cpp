#include "io/image_io.h"
#include "core/read_faults.h"
#include "io/file_util.h"
#include "io/png_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace af::io {

PngWindow autoWindow(const Image& image) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (float v : image.pixels)
    if (std::isfinite(v)) {
      lo = std::min(lo, double(v));
      hi = std::max(hi, double(v));
    }
  if (!(lo < hi)) {
    const double c = std::isfinite(lo) ? lo : 0.0;
    return {c - 1.0, c + 1.0};
  }
  return {lo, hi};
}

Status writePng(const Image& image, const std::string& path, PngWindow window, int bits) {
  if (image.width < 1 || image.height < 1 || image.pixels.size() != size_t(image.width) * image.height * image.channels)
    return makeError(ErrorCode::InvalidArgument, "writing '" + path + "': image has no pixels");
  if (bits != 8 && bits != 16) return makeError(ErrorCode::InvalidArgument, "PNG bit depth must be 8 or 16");
  if (!(window.high > window.low) || !std::isfinite(window.low) || !std::isfinite(window.high))
    return makeError(ErrorCode::InvalidArgument, "writing '" + path + "': display window is empty or not finite");
  const int channels = image.channels;
  if (channels != 1 && channels != 3 && channels != 4)
    return makeError(ErrorCode::InvalidArgument, "writing '" + path + "': PNG needs 1, 3 or 4 channels");
  const double maxOut = bits == 8 ? 255.0 : 65535.0;
  const int depth = bits == 8 ? CV_8U : CV_16U;
  cv::Mat mat(image.height, image.width, CV_MAKETYPE(depth, channels));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < channels; ++c) {
        // OpenCV stores colour as BGR(A).
        const int src = channels >= 3 && c < 3 ? 2 - c : c;
        double v = image.at(x, y, src);
        v = channels == 1 ? (v - window.low) / (window.high - window.low) : v;
        v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
        const double q = std::nearbyint(v * maxOut);
        if (bits == 8) mat.ptr<uint8_t>(y)[x * channels + c] = uint8_t(q);
        else mat.ptr<uint16_t>(y)[x * channels + c] = uint16_t(q);
      }
  // OpenCV picks the encoder from the extension, so the temporary keeps it.
  AF_ASSIGN(OutputFile out, OutputFile::begin(path, OutputFile::TempName::KeepExtension));
  bool written = false;
  try {
    written = cv::imwrite(out.tempPath(), mat);
  } catch (const cv::Exception& e) {
    written = false;
  }
  if (!written) return makeError(ErrorCode::IoError, "cannot write '" + path + "' (folder not writable, or disk full?)");
  return out.commit();
}

Status checkImageSize(const std::string& path, int widthPx, int heightPx, const ImageLimits& limits) {
  const std::string why = limits.reason.empty() ? "" : " (" + limits.reason + ")";
  if (widthPx < 1 || heightPx < 1)
    return makeError(ErrorCode::InvalidFile, "image '" + path + "' has no pixels (" + std::to_string(widthPx) + " x " +
                                                 std::to_string(heightPx) + ")");
  if (widthPx > limits.maxWidthPx || heightPx > limits.maxHeightPx || int64_t(widthPx) * heightPx > limits.maxPixels)
    return makeError(ErrorCode::InvalidFile,
                     "image '" + path + "' is " + std::to_string(widthPx) + " x " + std::to_string(heightPx) +
                         " px, more than the " + std::to_string(limits.maxWidthPx) + " x " +
                         std::to_string(limits.maxHeightPx) + " px (" + std::to_string(limits.maxPixels) +
                         " pixels) allowed" + why + "; refused before decoding");
  return {};
}

Result<Image> readImage(const std::string& path, const ImageLimits& limits) {
  AF_TRY(checkInputFile(path, "image"));
  AF_TRY(checkInjectedReadFault(path));
  // cv::imread picks its decoder from the content, not the name, and Debian's OpenCV carries a
  // GDCM decoder: a file named .png that looks enough like DICOM went to GDCM, whose asserts
  // abort the process (found by fuzz_frames). Only PNG and TIFF signatures are decoded: PNG by
  // libpng, TIFF by OpenCV, whose TIFF decoder is the one that matches a TIFF signature.
  {
    std::ifstream in(path, std::ios::binary);
    unsigned char magic[8] = {};
    in.read(reinterpret_cast<char*>(magic), sizeof magic);
    const bool png = in.gcount() == 8 && std::memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0;
    const bool tiff = in.gcount() >= 4 && (std::memcmp(magic, "II*\0", 4) == 0 || std::memcmp(magic, "MM\0*", 4) == 0);
    if (png) return readPng(path, limits);
    if (!tiff) return makeError(ErrorCode::InvalidFile, "'" + path + "' is not a PNG or TIFF file (no PNG/TIFF signature)");
  }
  cv::Mat mat;
  try {
    mat = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return makeError(ErrorCode::InvalidFile, "cannot decode image '" + path + "': " + e.what());
  }
  if (mat.empty()) return makeError(ErrorCode::InvalidFile, "cannot decode image '" + path + "' (a damaged TIFF?)");
  AF_TRY(checkImageSize(path, mat.cols, mat.rows, limits));
  const int depth = mat.depth();
  if (depth != CV_8U && depth != CV_16U)
    return makeError(ErrorCode::Unsupported, "image '" + path + "' is not 8- or 16-bit");
  const int channels = mat.channels() >= 3 ? 3 : 1;
  const double scale = depth == CV_8U ? 1.0 / 255.0 : 1.0 / 65535.0;
  Image image(mat.cols, mat.rows, channels);
  for (int y = 0; y < mat.rows; ++y)
    for (int x = 0; x < mat.cols; ++x)
      for (int c = 0; c < channels; ++c) {
        const int src = channels == 3 ? 2 - c : 0;
        const double v = depth == CV_8U ? mat.ptr<uint8_t>(y)[x * mat.channels() + src]
                                        : mat.ptr<uint16_t>(y)[x * mat.channels() + src];
        image.at(x, y, c) = float(v * scale);
      }
  return image;
}

}  // namespace af::io

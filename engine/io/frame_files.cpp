#include "core/image_resample.h"
#include "core/read_faults.h"
#include "io/frame_files.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "io/image_io.h"
#include "io/output_file.h"

namespace af::io {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxFramePx = 16384;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool isVideoExtension(const std::string& ext) {
  static const char* kVideo[] = {".avi", ".mp4", ".mkv", ".mov", ".mpg", ".mpeg", ".webm"};
  return std::any_of(std::begin(kVideo), std::end(kVideo), [&](const char* e) { return ext == e; });
}
bool isFrameExtension(const std::string& ext) { return ext == ".png" || ext == ".tif" || ext == ".tiff"; }

Status checkRate(double fps) {
  return checkRange(fps, kFramesPerSecondRange, "frame rate");
}

// Natural order: runs of digits compare by value (then by length, so "01" < "1" stays total).
bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit((unsigned char)a[i]) && std::isdigit((unsigned char)b[j])) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit((unsigned char)a[ie])) ++ie;
      while (je < b.size() && std::isdigit((unsigned char)b[je])) ++je;
      size_t is = i, js = j;  // skip leading zeros for the value comparison
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i > je - j;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return (unsigned char)a[i] < (unsigned char)b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::string sizeText(int w, int h) { return std::to_string(w) + " x " + std::to_string(h); }

class ImageSequenceSource final : public FrameSource {
 public:
  ImageSequenceSource(std::vector<std::string> files, double fps, Image first)
      : files_(std::move(files)), fps_(fps), width_(first.width), height_(first.height), first_(std::move(first)) {}
  Result<std::optional<FluoroFrame>> next() override {
    if (index_ >= files_.size()) return std::optional<FluoroFrame>{};
    Image image;
    if (index_ == 0 && first_.width > 0) {
      image = std::move(first_);  // already decoded by openFrameSource
      first_ = Image();
    } else {
      auto read = readImage(files_[index_]);
      if (!read.ok()) return read.error();
      image = std::move(read).value();
    }
    if (image.width != width_ || image.height != height_)
      return makeError(ErrorCode::InvalidFile, "frame '" + files_[index_] + "' is " + sizeText(image.width, image.height) +
                                                   ", the sequence (from '" + files_.front() + "') is " +
                                                   sizeText(width_, height_));
    FluoroFrame f{luminance(image), int(index_), double(index_) / fps_};
    ++index_;
    return std::optional<FluoroFrame>(std::move(f));
  }
  double framesPerSecond() const override { return fps_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string describe() const override { return std::to_string(files_.size()) + " image files"; }

 private:
  std::vector<std::string> files_;
  size_t index_ = 0;
  double fps_;
  int width_, height_;
  Image first_;
};

class VideoSource final : public FrameSource {
 public:
  VideoSource(cv::VideoCapture capture, std::string path, double fps, int w, int h)
      : capture_(std::move(capture)), path_(std::move(path)), fps_(fps), width_(w), height_(h) {}
  Result<std::optional<FluoroFrame>> next() override {
    cv::Mat mat;
    if (!capture_.read(mat) || mat.empty()) return std::optional<FluoroFrame>{};
    if (mat.cols != width_ || mat.rows != height_)
      return makeError(ErrorCode::InvalidFile, "video '" + path_ + "' frame " + std::to_string(index_) + " is " +
                                                   sizeText(mat.cols, mat.rows) + ", not " + sizeText(width_, height_));
    const bool wide = mat.depth() == CV_16U;
    if (!wide && mat.depth() != CV_8U)
      return makeError(ErrorCode::Unsupported, "video '" + path_ + "' decodes to neither 8- nor 16-bit samples");
    Image image(mat.cols, mat.rows);
    const int ch = mat.channels();
    const double scale = wide ? 1.0 / 65535.0 : 1.0 / 255.0;
    // Decoders hand out BGR even for grey sources; luma weights keep colour videos sensible.
    const double weights[3] = {0.114, 0.587, 0.299};
    for (int y = 0; y < mat.rows; ++y)
      for (int x = 0; x < mat.cols; ++x) {
        double v = 0.0;
        for (int c = 0; c < ch; ++c) {
          const double s = wide ? mat.ptr<uint16_t>(y)[x * ch + c] : mat.ptr<uint8_t>(y)[x * ch + c];
          v += (ch >= 3 ? (c < 3 ? weights[c] : 0.0) : 1.0 / ch) * s;
        }
        image.at(x, y) = float(v * scale);
      }
    FluoroFrame f{std::move(image), index_, double(index_) / fps_};
    ++index_;
    return std::optional<FluoroFrame>(std::move(f));
  }
  double framesPerSecond() const override { return fps_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string describe() const override { return "video '" + path_ + "'"; }

 private:
  cv::VideoCapture capture_;
  std::string path_;
  int index_ = 0;
  double fps_;
  int width_, height_;
};

Status checkFrame(const Image& frame, int width, int height, bool closed, const std::string& what) {
  if (closed) return makeError(ErrorCode::InvalidArgument, "writing " + what + ": the writer is already closed");
  if (frame.width != width || frame.height != height || frame.channels != 1)
    return makeError(ErrorCode::InvalidArgument, "writing " + what + ": frame is " + sizeText(frame.width, frame.height) +
                                                     " with " + std::to_string(frame.channels) + " channel(s), expected " +
                                                     sizeText(width, height) + " grey");
  return {};
}

class ImageSequenceWriter final : public FrameWriter {
 public:
  ImageSequenceWriter(std::string dir, int w, int h, int bits) : dir_(std::move(dir)), width_(w), height_(h), bits_(bits) {}
  Status write(const Image& frame) override {
    AF_TRY(checkFrame(frame, width_, height_, closed_, "frame folder '" + dir_ + "'"));
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", count_);
    AF_TRY(writePng(frame, (fs::path(dir_) / name).string(), {0.0, 1.0}, bits_));
    ++count_;
    return {};
  }
  Status close() override {
    closed_ = true;
    return {};
  }

 private:
  std::string dir_;
  int width_, height_, bits_;
  int count_ = 0;
  bool closed_ = false;
};

class VideoWriter final : public FrameWriter {
 public:
  VideoWriter(cv::VideoWriter writer, OutputFile out, int w, int h)
      : writer_(std::move(writer)), out_(std::move(out)), path_(out_.path()), width_(w), height_(h) {}
  // Abandoned: out_ removes the partial file rather than leave it looking valid.
  ~VideoWriter() override { writer_.release(); }
  Status write(const Image& frame) override {
    AF_TRY(checkFrame(frame, width_, height_, closed_, "video '" + path_ + "'"));
    cv::Mat mat(height_, width_, CV_8UC1);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const float v = frame.at(x, y);
        mat.at<uint8_t>(y, x) = uint8_t(std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f : 0.0f);
      }
    try {
      writer_.write(mat);
    } catch (const cv::Exception& e) {
      return makeError(ErrorCode::IoError, "writing video '" + path_ + "': " + e.what());
    }
    ++count_;
    return {};
  }
  Status close() override {
    if (closed_) return makeError(ErrorCode::InvalidArgument, "video '" + path_ + "' is already closed");
    writer_.release();
    closed_ = true;
    if (count_ == 0) {  // a video without frames does not decode; do not leave one behind
      out_.discard();
      return makeError(ErrorCode::InvalidArgument, "video '" + path_ + "' got no frames; nothing written");
    }
    return out_.commit();
  }

 private:
  cv::VideoWriter writer_;
  OutputFile out_;
  std::string path_;
  int width_, height_;
  int count_ = 0;
  bool closed_ = false;
};

Result<std::unique_ptr<FrameSource>> openSequence(std::vector<std::string> files, double fps) {
  auto first = readImage(files.front());
  if (!first.ok()) return first.error();
  return std::unique_ptr<FrameSource>(new ImageSequenceSource(std::move(files), fps, std::move(first).value()));
}

}  // namespace

Result<std::vector<std::string>> listFrameFiles(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return makeError(ErrorCode::IoError, "no frame folder at '" + folder + "'");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    if (entry.is_regular_file(ec) && isFrameExtension(lower(entry.path().extension().string())))
      files.push_back(entry.path().string());
  }
  if (ec) return makeError(ErrorCode::IoError, "cannot list frame folder '" + folder + "': " + ec.message());
  if (files.empty()) return makeError(ErrorCode::InvalidFile, "frame folder '" + folder + "' holds no .png/.tif frames");
  std::sort(files.begin(), files.end(), naturalLess);
  return files;
}

Result<std::unique_ptr<FrameSource>> openFrameSource(const std::string& path, double fps) {
  AF_TRY(checkRate(fps));
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    AF_ASSIGN(std::vector<std::string> files, listFrameFiles(path));
    return openSequence(std::move(files), fps);
  }
  if (!fs::is_regular_file(path, ec)) return makeError(ErrorCode::IoError, "no frame folder or video at '" + path + "'");
  const std::string ext = lower(fs::path(path).extension().string());
  if (isFrameExtension(ext)) return openSequence({path}, fps);
  if (!isVideoExtension(ext))
    return makeError(ErrorCode::Unsupported, "'" + path + "' is neither a frame folder, a PNG/TIFF frame nor a video file");
  // FFmpeg, then OpenCV's own MJPEG reader; never CAP_ANY, whose GStreamer and image-pattern
  // back-ends print errors of their own for files they cannot read.
  AF_TRY(checkInjectedReadFault(path));
  cv::VideoCapture capture;
  for (const int backend : {int(cv::CAP_FFMPEG), int(cv::CAP_OPENCV_MJPEG)}) {
    try {
      if (capture.open(path, backend)) break;
    } catch (const cv::Exception& e) {
      return makeError(ErrorCode::InvalidFile, "cannot open video '" + path + "': " + e.what());
    }
  }
  if (!capture.isOpened()) return makeError(ErrorCode::InvalidFile, "cannot decode video '" + path + "'");
  const int w = int(capture.get(cv::CAP_PROP_FRAME_WIDTH)), h = int(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (w < 1 || h < 1 || w > kMaxFramePx || h > kMaxFramePx)
    return makeError(ErrorCode::InvalidFile, "video '" + path + "' reports an invalid frame size " + sizeText(w, h));
  const double fileFps = capture.get(cv::CAP_PROP_FPS);
  return std::unique_ptr<FrameSource>(
      new VideoSource(std::move(capture), path, fileFps > 0.0 && fileFps <= 1000.0 ? fileFps : fps, w, h));
}

Result<std::unique_ptr<FrameWriter>> createFrameWriter(const std::string& path, int width, int height, double fps,
                                                       int pngBits) {
  if (width < 1 || height < 1 || width > kMaxFramePx || height > kMaxFramePx)
    return makeError(ErrorCode::InvalidArgument, "frame size must be 1.." + std::to_string(kMaxFramePx) + " pixels per side");
  AF_TRY(checkRate(fps));
  const std::string ext = lower(fs::path(path).extension().string());
  if (!isVideoExtension(ext)) {
    if (pngBits != 8 && pngBits != 16) return makeError(ErrorCode::InvalidArgument, "PNG frames are 8 or 16 bit");
    std::error_code ec;
    fs::create_directories(path, ec);
    if (!fs::is_directory(path, ec)) return makeError(ErrorCode::IoError, "cannot create frame folder '" + path + "'");
    return std::unique_ptr<FrameWriter>(new ImageSequenceWriter(path, width, height, pngBits));
  }
  if (ext != ".avi") return makeError(ErrorCode::Unsupported, "video output is written as .avi (MJPG), not '" + ext + "'");
  // OpenCV picks the container from the extension, so the temporary keeps it.
  AF_ASSIGN(OutputFile out, OutputFile::begin(path, OutputFile::TempName::KeepExtension));
  cv::VideoWriter writer;
  try {
    writer.open(out.tempPath(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(width, height), false);
  } catch (const cv::Exception& e) {
    return makeError(ErrorCode::IoError, "cannot create video '" + path + "': " + e.what());
  }
  if (!writer.isOpened()) return makeError(ErrorCode::IoError, "cannot create video '" + path + "' (folder missing?)");
  return std::unique_ptr<FrameWriter>(new VideoWriter(std::move(writer), std::move(out), width, height));
}

}  // namespace af::io

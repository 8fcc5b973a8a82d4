#include "io/frame_files.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "io/image_io.h"

namespace af::io {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool isVideoExtension(const std::string& ext) {
  static const char* kVideo[] = {".avi", ".mp4", ".mkv", ".mov", ".mpg", ".mpeg", ".webm"};
  return std::any_of(std::begin(kVideo), std::end(kVideo), [&](const char* e) { return ext == e; });
}

Image toGrey(const Image& image) {
  if (image.channels == 1) return image;
  Image grey(image.width, image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      grey.at(x, y) = 0.299f * image.at(x, y, 0) + 0.587f * image.at(x, y, 1) + 0.114f * image.at(x, y, 2);
  return grey;
}

class ImageSequenceSource final : public FrameSource {
 public:
  ImageSequenceSource(std::vector<std::string> files, double fps, int w, int h)
      : files_(std::move(files)), fps_(fps), width_(w), height_(h) {}
  Result<std::optional<FluoroFrame>> next() override {
    if (index_ >= files_.size()) return std::optional<FluoroFrame>{};
    auto image = readImage(files_[index_]);
    if (!image.ok()) return image.error();
    if (image->width != width_ || image->height != height_)
      return makeError(ErrorCode::InvalidFile, "frame '" + files_[index_] + "' is " + std::to_string(image->width) +
                                                   " x " + std::to_string(image->height) + ", the sequence is " +
                                                   std::to_string(width_) + " x " + std::to_string(height_));
    FluoroFrame f{toGrey(*image), int(index_), double(index_) / fps_};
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
};

class VideoSource final : public FrameSource {
 public:
  VideoSource(cv::VideoCapture capture, std::string path, double fps, int w, int h)
      : capture_(std::move(capture)), path_(std::move(path)), fps_(fps), width_(w), height_(h) {}
  Result<std::optional<FluoroFrame>> next() override {
    cv::Mat mat;
    if (!capture_.read(mat) || mat.empty()) return std::optional<FluoroFrame>{};
    Image image(mat.cols, mat.rows);
    const double scale = mat.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0;
    for (int y = 0; y < mat.rows; ++y)
      for (int x = 0; x < mat.cols; ++x) {
        double v = 0.0;
        for (int c = 0; c < mat.channels(); ++c)
          v += mat.depth() == CV_16U ? mat.ptr<uint16_t>(y)[x * mat.channels() + c] : mat.ptr<uint8_t>(y)[x * mat.channels() + c];
        image.at(x, y) = float(v * scale / mat.channels());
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

class ImageSequenceWriter final : public FrameWriter {
 public:
  explicit ImageSequenceWriter(std::string dir) : dir_(std::move(dir)) {}
  Status write(const Image& frame) override {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", count_++);
    return writePng(frame, (fs::path(dir_) / name).string(), {0.0, 1.0}, 16);
  }
  Status close() override { return {}; }

 private:
  std::string dir_;
  int count_ = 0;
};

class VideoWriter final : public FrameWriter {
 public:
  VideoWriter(cv::VideoWriter writer, std::string tmp, std::string path, int w, int h)
      : writer_(std::move(writer)), tmp_(std::move(tmp)), path_(std::move(path)), width_(w), height_(h) {}
  ~VideoWriter() override {
    if (!closed_) {  // abandoned: remove the partial file rather than leave it looking valid
      writer_.release();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  Status write(const Image& frame) override {
    if (frame.width != width_ || frame.height != height_)
      return makeError(ErrorCode::InvalidArgument, "frame size differs from the video's");
    cv::Mat mat(height_, width_, CV_8UC1);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        mat.at<uint8_t>(y, x) = uint8_t(std::clamp(frame.at(x, y), 0.0f, 1.0f) * 255.0f + 0.5f);
    writer_.write(mat);
    return {};
  }
  Status close() override {
    writer_.release();
    closed_ = true;
    return commitTempFile(tmp_, path_);
  }

 private:
  cv::VideoWriter writer_;
  std::string tmp_, path_;
  int width_, height_;
  bool closed_ = false;
};

}  // namespace

Result<std::unique_ptr<FrameSource>> openFrameSource(const std::string& path, double fps) {
  if (!(fps > 0.0 && fps <= 1000.0)) return makeError(ErrorCode::InvalidArgument, "frame rate must be in (0, 1000]");
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      const std::string ext = lower(entry.path().extension().string());
      if (entry.is_regular_file() && (ext == ".png" || ext == ".tif" || ext == ".tiff")) files.push_back(entry.path().string());
    }
    if (files.empty()) return makeError(ErrorCode::InvalidFile, "frame folder '" + path + "' holds no .png/.tif frames");
    std::sort(files.begin(), files.end());
    auto first = readImage(files.front());
    if (!first.ok()) return first.error();
    return std::unique_ptr<FrameSource>(new ImageSequenceSource(std::move(files), fps, first->width, first->height));
  }
  if (!fs::is_regular_file(path, ec)) return makeError(ErrorCode::IoError, "no frame folder or video at '" + path + "'");
  if (!isVideoExtension(lower(fs::path(path).extension().string())))
    return makeError(ErrorCode::Unsupported, "'" + path + "' is neither a frame folder nor a video file");
  cv::VideoCapture capture;
  try {
    capture.open(path);
  } catch (const cv::Exception& e) {
    return makeError(ErrorCode::InvalidFile, "cannot open video '" + path + "': " + e.what());
  }
  if (!capture.isOpened()) return makeError(ErrorCode::InvalidFile, "cannot decode video '" + path + "'");
  const int w = int(capture.get(cv::CAP_PROP_FRAME_WIDTH)), h = int(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    return makeError(ErrorCode::InvalidFile, "video '" + path + "' reports an invalid frame size");
  const double fileFps = capture.get(cv::CAP_PROP_FPS);
  return std::unique_ptr<FrameSource>(
      new VideoSource(std::move(capture), path, fileFps > 0.0 && fileFps < 1000.0 ? fileFps : fps, w, h));
}

Result<std::unique_ptr<FrameWriter>> createFrameWriter(const std::string& path, int width, int height, double fps) {
  if (width < 1 || height < 1) return makeError(ErrorCode::InvalidArgument, "frame size must be positive");
  const std::string ext = lower(fs::path(path).extension().string());
  if (!isVideoExtension(ext)) {
    std::error_code ec;
    fs::create_directories(path, ec);
    if (!fs::is_directory(path, ec)) return makeError(ErrorCode::IoError, "cannot create frame folder '" + path + "'");
    return std::unique_ptr<FrameWriter>(new ImageSequenceWriter(path));
  }
  if (ext != ".avi") return makeError(ErrorCode::Unsupported, "video output is written as .avi (MJPG)");
  const std::string tmp = tempPathFor(path);
  cv::VideoWriter writer;
  try {
    writer.open(tmp, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(width, height), false);
  } catch (const cv::Exception& e) {
    return makeError(ErrorCode::IoError, "cannot create video '" + path + "': " + e.what());
  }
  if (!writer.isOpened()) return makeError(ErrorCode::IoError, "cannot create video '" + path + "'");
  return std::unique_ptr<FrameWriter>(new VideoWriter(std::move(writer), tmp, path, width, height));
}

}  // namespace af::io

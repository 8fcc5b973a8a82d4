// Fluoroscopy frame files: PNG sequences (8 and 16 bit), TIFF, MJPG video, written and read
// back through the FrameSource interface, and the bad inputs that must fail with clear errors.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/frame_files.h"
#include "io/image_io.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;

namespace {

// A gradient plus a moving bright square, quantised to 16-bit codes so the 16-bit round trip
// can be checked exactly.
Image testFrame(int w, int h, int index) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool square = std::abs(x - (8 + 3 * index)) < 4 && std::abs(y - h / 2) < 4;
      const double v = square ? 0.95 : 0.1 + 0.6 * double(x + 2 * y) / double(w + 2 * h);
      image.at(x, y) = float(std::nearbyint(v * 65535.0) / 65535.0);
    }
  return image;
}

std::vector<FluoroFrame> readAll(FrameSource& source) {
  std::vector<FluoroFrame> frames;
  for (;;) {
    auto f = source.next();
    REQUIRE(f.ok());
    if (!f->has_value()) break;
    frames.push_back(std::move(**f));
  }
  return frames;
}

void writeSequence(const std::string& path, int w, int h, int count, int bits, double fps = 15.0) {
  auto writer = io::createFrameWriter(path, w, h, fps, bits);
  REQUIRE(writer.ok());
  for (int i = 0; i < count; ++i) REQUIRE((*writer)->write(testFrame(w, h, i)).ok());
  REQUIRE((*writer)->close().ok());
}

}  // namespace

TEST_CASE("16-bit PNG sequences round-trip every value through openFrameSource", "[fluoro][frames]") {
  const std::string dir = test::makeTempDir("frames16") + "/seq";
  writeSequence(dir, 40, 24, 5, 16);
  auto source = io::openFrameSource(dir, 30.0);
  REQUIRE(source.ok());
  CHECK((*source)->width() == 40);
  CHECK((*source)->height() == 24);
  CHECK((*source)->framesPerSecond() == 30.0);
  const auto frames = readAll(**source);
  REQUIRE(frames.size() == 5);
  for (int i = 0; i < 5; ++i) {
    CHECK(frames[i].index == i);
    CHECK(frames[i].timeSeconds == Approx(i / 30.0));
    const Image expected = testFrame(40, 24, i);
    double maxError = 0.0;
    for (size_t p = 0; p < expected.pixels.size(); ++p)
      maxError = std::max(maxError, double(std::abs(expected.pixels[p] - frames[i].image.pixels[p])));
    CHECK(maxError < 0.5 / 65535.0);
  }
}

TEST_CASE("8-bit PNG sequences read back within one grey level", "[fluoro][frames]") {
  const std::string dir = test::makeTempDir("frames8") + "/seq";
  writeSequence(dir, 32, 20, 3, 8);
  const cv::Mat first = cv::imread(dir + "/frame_00000.png", cv::IMREAD_UNCHANGED);
  CHECK(first.depth() == CV_8U);
  auto source = io::openFrameSource(dir);
  REQUIRE(source.ok());
  const auto frames = readAll(**source);
  REQUIRE(frames.size() == 3);
  const Image expected = testFrame(32, 20, 2);
  for (size_t p = 0; p < expected.pixels.size(); ++p) REQUIRE(std::abs(expected.pixels[p] - frames[2].image.pixels[p]) <= 0.5f / 255.0f + 1e-6f);
}

TEST_CASE("frame folders are read in natural name order, TIFF included, hidden files skipped", "[fluoro][frames]") {
  const std::string dir = test::makeTempDir("natural");
  // img2 must come before img10; values encode the intended order.
  const char* names[] = {"img10.tif", "img2.png", "img1.tiff"};
  const uint16_t values[] = {30000, 20000, 10000};
  for (int k = 0; k < 3; ++k) REQUIRE(cv::imwrite(dir + "/" + names[k], cv::Mat(6, 8, CV_16UC1, cv::Scalar(values[k]))));
  REQUIRE(cv::imwrite(dir + "/.tmp-123-0-img0.png", cv::Mat(3, 3, CV_8UC1, cv::Scalar(0))));
  std::ofstream(dir + "/notes.txt") << "not a frame";
  auto source = io::openFrameSource(dir);
  REQUIRE(source.ok());
  const auto frames = readAll(**source);
  REQUIRE(frames.size() == 3);
  CHECK(frames[0].image.at(0, 0) == Approx(10000 / 65535.0));
  CHECK(frames[1].image.at(0, 0) == Approx(20000 / 65535.0));
  CHECK(frames[2].image.at(0, 0) == Approx(30000 / 65535.0));
}

TEST_CASE("MJPG videos round-trip frame count, size, rate and approximate values", "[fluoro][frames]") {
  const std::string path = test::makeTempDir("video") + "/run.avi";
  writeSequence(path, 64, 48, 6, 8, 30.0);
  REQUIRE(fs::is_regular_file(path));
  auto source = io::openFrameSource(path);
  REQUIRE(source.ok());
  CHECK((*source)->width() == 64);
  CHECK((*source)->height() == 48);
  CHECK((*source)->framesPerSecond() == Approx(30.0));
  const auto frames = readAll(**source);
  REQUIRE(frames.size() == 6);
  // JPEG is lossy; the mean error stays within a few grey levels on this smooth content.
  const Image expected = testFrame(64, 48, 3);
  double sumError = 0.0;
  for (size_t p = 0; p < expected.pixels.size(); ++p) sumError += std::abs(expected.pixels[p] - frames[3].image.pixels[p]);
  CHECK(sumError / double(expected.pixels.size()) < 4.0 / 255.0);
  // The bright square moves 3 px per frame: its column of maximum follows.
  auto brightestColumn = [](const Image& im) {
    int best = 0;
    for (int x = 0; x < im.width; ++x)
      if (im.at(x, im.height / 2) > im.at(best, im.height / 2)) best = x;
    return best;
  };
  CHECK(std::abs(brightestColumn(frames[0].image) - 8) <= 3);
  CHECK(std::abs(brightestColumn(frames[4].image) - 20) <= 3);
}

TEST_CASE("an abandoned or empty video leaves no file behind", "[fluoro][frames]") {
  const std::string dir = test::makeTempDir("abandon");
  {
    auto writer = io::createFrameWriter(dir + "/partial.avi", 16, 16, 15.0);
    REQUIRE(writer.ok());
    REQUIRE((*writer)->write(testFrame(16, 16, 0)).ok());
  }
  CHECK_FALSE(fs::exists(dir + "/partial.avi"));
  auto empty = io::createFrameWriter(dir + "/empty.avi", 16, 16, 15.0);
  REQUIRE(empty.ok());
  CHECK_FALSE((*empty)->close().ok());
  CHECK_FALSE(fs::exists(dir + "/empty.avi"));
  CHECK(fs::is_empty(dir));  // no temporary files either
}

TEST_CASE("bad frame inputs fail with messages that name the problem", "[fluoro][frames][bad-input]") {
  const std::string dir = test::makeTempDir("badframes");
  SECTION("missing folder") {
    auto r = io::openFrameSource(dir + "/nope");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("no frame folder or video") && Catch::Contains("nope"));
  }
  SECTION("empty folder") {
    fs::create_directories(dir + "/empty");
    auto r = io::openFrameSource(dir + "/empty");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("holds no .png/.tif frames"));
  }
  SECTION("mixed frame sizes: the odd frame is named at next()") {
    fs::create_directories(dir + "/mixed");
    REQUIRE(cv::imwrite(dir + "/mixed/a1.png", cv::Mat(8, 8, CV_8UC1, cv::Scalar(10))));
    REQUIRE(cv::imwrite(dir + "/mixed/a2.png", cv::Mat(9, 8, CV_8UC1, cv::Scalar(10))));
    auto r = io::openFrameSource(dir + "/mixed");
    REQUIRE(r.ok());
    REQUIRE((*r)->next().ok());
    auto second = (*r)->next();
    REQUIRE_FALSE(second.ok());
    CHECK_THAT(second.error().message, Catch::Contains("a2.png") && Catch::Contains("8 x 9") && Catch::Contains("8 x 8"));
  }
  SECTION("non-video file") {
    std::ofstream(dir + "/notes.txt") << "text";
    auto r = io::openFrameSource(dir + "/notes.txt");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("neither a frame folder"));
  }
  SECTION("a text file named .avi") {
    std::ofstream(dir + "/fake.avi") << "this is not a video";
    auto r = io::openFrameSource(dir + "/fake.avi");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("cannot") && Catch::Contains("fake.avi"));
  }
  SECTION("a corrupt PNG in a sequence") {
    fs::create_directories(dir + "/corrupt");
    std::ofstream(dir + "/corrupt/f1.png") << "garbage";
    auto r = io::openFrameSource(dir + "/corrupt");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("f1.png"));
  }
  SECTION("bad frame rates") {
    writeSequence(dir + "/ok", 8, 8, 1, 8);
    for (double fps : {0.0, -15.0, std::nan(""), 5000.0}) {
      auto r = io::openFrameSource(dir + "/ok", fps);
      REQUIRE_FALSE(r.ok());
      CHECK_THAT(r.error().message, Catch::Contains("frame rate"));
      auto w = io::createFrameWriter(dir + "/v.avi", 8, 8, fps);
      REQUIRE_FALSE(w.ok());
      CHECK_THAT(w.error().message, Catch::Contains("frame rate"));
    }
  }
  SECTION("writers reject wrong frame sizes, unsupported containers and bit depths") {
    auto w = io::createFrameWriter(dir + "/seq", 8, 8, 15.0);
    REQUIRE(w.ok());
    auto bad = (*w)->write(testFrame(9, 8, 0));
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error().message, Catch::Contains("9 x 8"));
    CHECK_FALSE(io::createFrameWriter(dir + "/x.mp4", 8, 8, 15.0).ok());
    CHECK_FALSE(io::createFrameWriter(dir + "/seq12", 8, 8, 15.0, 12).ok());
    CHECK_FALSE(io::createFrameWriter(dir + "/seq0", 0, 8, 15.0).ok());
  }
}

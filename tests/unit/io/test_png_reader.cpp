// PNG through libpng (io/png_reader.h): the same values as OpenCV's decoder for every layout
// the writers produce, and, where imread was lenient, refusals: a damaged zlib checksum that
// libpng only warned about, and a header claiming more pixels than the caller allows, refused
// before any pixel buffer exists (issue 18).
#include <catch2/catch.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/image_io.h"
#include "support/test_paths.h"
#include "unit/io/alloc_probe.h"

using namespace af;

TEST_CASE("PNGs read through libpng hold the values OpenCV decodes, for 8/16-bit grey, RGB and RGBA", "[io][png]") {
  const std::string dir = test::makeTempDir("png-layouts");
  for (const int depth : {CV_8U, CV_16U})
    for (const int channels : {1, 3, 4}) {
      cv::Mat mat(5, 7, CV_MAKETYPE(depth, channels));
      cv::randu(mat, 0, depth == CV_8U ? 256 : 65536);
      const std::string path = dir + "/img_" + std::to_string(depth) + "_" + std::to_string(channels) + ".png";
      REQUIRE(cv::imwrite(path, mat));
      const auto image = io::readImage(path);
      INFO(path << ": " << (image.ok() ? "" : image.error().message));
      REQUIRE(image.ok());
      REQUIRE(image->width == 7);
      REQUIRE(image->height == 5);
      REQUIRE(image->channels == (channels == 1 ? 1 : 3));  // alpha dropped
      const double scale = depth == CV_8U ? 1.0 / 255.0 : 1.0 / 65535.0;
      for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x)
          for (int c = 0; c < image->channels; ++c) {
            const int src = image->channels == 3 ? 2 - c : 0;  // OpenCV holds BGR(A)
            const double v = depth == CV_8U ? mat.ptr<uint8_t>(y)[x * channels + src] : mat.ptr<uint16_t>(y)[x * channels + src];
            CHECK(image->at(x, y, c) == float(v * scale));
          }
    }
}

TEST_CASE("a PNG whose data checksum or chunk CRC fails is refused, not warned about", "[io][png]") {
  const std::pair<const char*, const char*> files[] = {
      {"frame_png_adler32.png", "incorrect data check"},  // OpenCV's imread loaded this one
      {"frame_png_idat_crc.png", "CRC error"},
      {"frame_png_iend_crc.png", "CRC error"},
  };
  for (const auto& [name, fragment] : files) {
    const std::string path = test::testDataDir() + "/bad_frames/" + name;
    const auto r = io::readImage(path);
    INFO(name << ": " << (r.ok() ? "read" : r.error().message));
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::InvalidFile);
    CHECK_THAT(r.error().message, Catch::Contains(path) && Catch::Contains(fragment));
  }
}

TEST_CASE("a PNG header claiming 20000 x 20000 pixels is refused before anything is decoded", "[io][png]") {
  const std::string path = test::testDataDir() + "/bad_frames/frame_png_20000x20000.png";
  test::resetLargestAllocation();
  const auto r = io::readImage(path);
  REQUIRE_FALSE(r.ok());
  CHECK(test::largestAllocation() < (size_t(1) << 20));
  CHECK_THAT(r.error().message, Catch::Contains("is 20000 x 20000 px") && Catch::Contains("refused before decoding"));
  // A caller's tighter bounds are named in the message.
  io::ImageLimits detector;
  detector.maxWidthPx = detector.maxHeightPx = 64;
  detector.maxPixels = 64 * 64;
  detector.reason = "the detector";
  const std::string small = test::makeTempDir("png-limits") + "/f.png";
  REQUIRE(io::writePng(Image(65, 10), small, {0.0, 1.0}).ok());
  const auto tooWide = io::readImage(small, detector);
  REQUIRE_FALSE(tooWide.ok());
  CHECK_THAT(tooWide.error().message, Catch::Contains("65 x 10 px") && Catch::Contains("(the detector)"));
  REQUIRE(io::writePng(Image(64, 64), small, {0.0, 1.0}).ok());
  CHECK(io::readImage(small, detector).ok());
}

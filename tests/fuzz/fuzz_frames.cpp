// Fluoroscopy frames: the input is written as a .png or .tif (by its magic; PNG otherwise) and
// read with readImage and as a one-frame source through openFrameSource (OpenCV decoders).
#include "fuzz_util.h"
#include "io/frame_files.h"
#include "io/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool tiff = size >= 4 && ((data[0] == 'I' && data[1] == 'I') || (data[0] == 'M' && data[1] == 'M'));
  const std::string path = af::fuzz::scratchDir() + (tiff ? "/frame.tif" : "/frame.png");
  af::fuzz::writeFile(path, data, size);
  af::fuzz::noThrow("readImage/openFrameSource", [&] {
    (void)af::io::readImage(path);
    auto source = af::io::openFrameSource(path);
    if (source.ok())
      for (int i = 0; i < 2; ++i) {
        auto frame = source.value()->next();
        if (!frame.ok() || !frame.value()) break;
      }
  });
  return 0;
}

// The element-length walk that runs on every DICOM file before GDCM sees it
// (io/dicom_element_walk.h), in process and at full speed: the part of the DICOM reader that is
// our own byte parsing, which fuzz_dicom (the production path, GDCM in a forked child whose
// coverage libFuzzer cannot see, ~25 inputs/s) cannot push hard. The input is the file's head;
// the file is walked once as exactly that and once as a larger file whose remainder the walk
// has not read (files over 16 MiB), with the extra size taken from the input's last 4 bytes.
#include <cstdlib>

#include "fuzz_util.h"
#include "io/dicom_element_walk.h"

namespace {
void check(const af::io::DicomElementWalk& w, uint64_t fileBytes) {
  if (!w.lengthsFit && w.whyNot.empty()) {
    std::fprintf(stderr, "walk refused a file without saying why\n");
    std::abort();
  }
  if (w.pixelDataRemaining > fileBytes) {
    std::fprintf(stderr, "walk reports %llu bytes after Pixel Data in a %llu-byte file\n",
                 (unsigned long long)w.pixelDataRemaining, (unsigned long long)fileBytes);
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> head(data, data + size);
  af::fuzz::noThrow("walkDicomElements", [&] {
    check(af::io::walkDicomElements(head, size), size);
    if (size >= 4) {
      const uint64_t extra = uint64_t(data[size - 4]) | (uint64_t(data[size - 3]) << 8) |
                             (uint64_t(data[size - 2]) << 16) | (uint64_t(data[size - 1]) << 24);
      check(af::io::walkDicomElements(head, size + extra), size + extra);
    }
  });
  return 0;
}

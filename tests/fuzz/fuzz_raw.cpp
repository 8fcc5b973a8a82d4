// Raw volume + JSON sidecar. Input layout: the first 2 bytes (little endian) give the sidecar's
// length n; bytes 2..2+n are the sidecar written as in.json, the rest is the data file in.raw.
// Seeds built by tools/fuzz.sh pair each sidecar of the corpus with its data.
#include "fuzz_util.h"
#include "io/raw_volume.h"
#include "io/volume_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  size_t n = size_t(data[0]) | (size_t(data[1]) << 8);
  if (n > size - 2) n = size - 2;
  const std::string dir = af::fuzz::scratchDir();
  af::fuzz::writeFile(dir + "/in.json", data + 2, n);
  af::fuzz::writeFile(dir + "/in.raw", data + 2 + n, size - 2 - n);
  af::fuzz::noThrow("readVolume(raw)", [&] {
    auto v = af::io::readVolume(dir + "/in.json");
    if (v.ok()) (void)af::io::volumeInfoJson(v.value()).dump();
  });
  return 0;
}

// Transform JSON ({"moving_from_fixed": 4x4}) through the file reader, rigid and not.
#include "fuzz_util.h"
#include "io/transform_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = af::fuzz::scratchDir() + "/t.json";
  af::fuzz::writeFile(path, data, size);
  af::fuzz::noThrow("readTransformFile", [&] {
    (void)af::io::readTransformFile(path, true);
    (void)af::io::readTransformFile(path, false);
  });
  return 0;
}

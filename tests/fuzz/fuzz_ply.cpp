// PLY meshes (ASCII and binary) through readPly.
#include "fuzz_util.h"
#include "io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = af::fuzz::scratchDir() + "/m.ply";
  af::fuzz::writeFile(path, data, size);
  af::fuzz::noThrow("readPly", [&] { (void)af::io::readPly(path); });
  return 0;
}

// NIfTI-1/2 reader: the input is written to a file (.nii.gz when it starts with the gzip magic,
// else .nii; the reader has no in-memory entry point) and read with readNiftiHeader and
// readVolume. Gzip seeds exercise the inflate path, plain ones the header logic.
#include <nlohmann/json.hpp>

#include "fuzz_util.h"
#include "io/nifti_reader.h"
#include "io/volume_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path = af::fuzz::scratchDir() + (gz ? "/in.nii.gz" : "/in.nii");
  af::fuzz::writeFile(path, data, size);
  af::fuzz::noThrow("readVolume(nifti)", [&] {
    auto header = af::io::readNiftiHeader(path);
    auto volume = af::io::readVolume(path);
    if (volume.ok()) {
      // A volume that loads must be usable: summary, ranges and geometry without UB.
      (void)af::io::volumeInfoJson(volume.value()).dump();
    }
  });
  return 0;
}

// The parent's side of the DICOM parser protocol (io/parser_protocol.h), in process: the input is
// the byte stream a parser child wrote, which after a crash, a GDCM bug or a cut-off pipe can be
// anything. readParserAnswer must return an answer, a protocol error or neither, never crash,
// and never allocate for what a header merely claims (libFuzzer's malloc limit, which follows
// -rss_limit_mb, turns a large allocation into a finding). A volume it returns must hold exactly
// the voxel bytes its dims need, all of which were in the input.
#include <cstdlib>

#include "fuzz_util.h"
#include "io/parser_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  af::fuzz::noThrow("readParserAnswer", [&] {
    af::io::ByteMessageSource source(data, size);
    const af::io::ParserAnswer a = af::io::readParserAnswer(source, "/series", [](const std::string&) {});
    if (a.answer && a.protocolError) {
      std::fprintf(stderr, "both an answer and a protocol error\n");
      std::abort();
    }
    if (a.answer && a.answer->ok()) {
      const af::Volume& v = a.answer->value();
      if (v.bytes().size() != size_t(v.voxelCount()) * v.voxelSize() || v.bytes().size() > size) {
        std::fprintf(stderr, "volume of %zu bytes for %lld voxels from a %zu-byte stream\n", v.bytes().size(),
                     (long long)v.voxelCount(), size);
        std::abort();
      }
    }
    if (a.answer && !a.answer->ok() && a.answer->error().message.size() > size) {
      std::fprintf(stderr, "error message longer than the stream\n");
      std::abort();
    }
  });
  return 0;
}

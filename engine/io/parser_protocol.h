// The messages the DICOM parser child sends its parent, and the parent's decoder of them.
// dicom_series.cpp runs GDCM in a forked child (io/subprocess.h) because a malformed file can
// abort() inside it; the child answers with
//   'F' path   the file it starts parsing (so that an abort can name it), any number
//   'N' text   a log line, any number
//   'E' int32 ErrorCode, message            the Result error, or
//   'V' dims 3 x int64, type uint8, worldFromVoxel 16 doubles (column-major), slope, intercept
//   'B' voxel bytes                          the volume (V then B)
// The decoder is apart from the pipe so that what a confused or dying child may write can be
// fuzzed in process (tests/fuzz/fuzz_dicom_answer.cpp). It checks every length and value
// against the engine's limits, and the voxel buffer grows only as voxel bytes arrive: nothing
// is allocated for what a header merely claims.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/result.h"
#include "core/volume.h"
#include "io/subprocess.h"

namespace af::io {

constexpr uint64_t kMaxParserTextMessage = 1 << 20;  // 'F', 'N' and 'E' payloads

// Payloads of the child's answer.
std::string volumeHeaderPayload(const Volume& v);  // 'V' (the voxel bytes follow as 'B')
std::string errorPayload(const Error& e);          // 'E'
// The InvalidFile error every protocol problem and parser failure is reported as.
Error malformedDicom(const std::string& what, const std::string& problem);
// One framed message: the tag, the payload length as a little-endian uint64, the payload.
std::string framedMessage(char tag, const std::string& payload);

// Framed messages held in memory.
class ByteMessageSource : public MessageSource {
 public:
  ByteMessageSource(const void* data, size_t size) : data_(static_cast<const unsigned char*>(data)), size_(size) {}
  Result<bool> nextHeader(char& tag, uint64_t& bytes) override;
  Status readPayload(void* dst, uint64_t bytes) override;

 private:
  const unsigned char* data_;
  size_t size_, at_ = 0;
};

struct ParserAnswer {
  std::optional<Result<Volume>> answer;  // the child's result ('E' or 'V' + 'B'), when it sent one
  std::optional<Error> protocolError;    // a malformed, cut-off or unreadable stream
  std::string lastFile;                  // the last 'F' path (names the file an abort hit)
};

// Reads messages until the answer, a protocol error or the end of the stream; 'N' lines go to
// log. `what` (the folder or file being read) names the source in error messages.
ParserAnswer readParserAnswer(MessageSource& source, const std::string& what,
                              const std::function<void(const std::string&)>& log);

}  // namespace af::io

// Small file helpers shared by the volume readers and writers: what lies at a path, bounded
// reading through zlib (plain and gzip files alike), atomic gzip writes, extension tests and
// byte swapping.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "io/output_file.h"

namespace af::io {

// Case-insensitive suffix test (".nii.gz", ".JSON").
bool hasSuffix(const std::string& path, const std::string& suffix);
// Size in bytes of a regular file, or an IoError naming the path.
Result<uint64_t> fileSizeBytes(const std::string& path);
bool isDirectory(const std::string& path);
bool isRegularFile(const std::string& path);
// File names that come from a file (JSON strings may hold "\u0000"): an embedded NUL would cut
// the name at the C library and open another file without a word. InvalidFile naming `what`.
Status checkFileNameText(const std::string& name, const std::string& what);
// What lies at `path`, a final symbolic link not followed, for messages: "a regular file",
// "a directory", "a FIFO", "a socket", "a character device", "a block device", "a symbolic
// link", "nothing" (absent).
std::string fileKindText(const std::string& path);
// Readers: OK for a regular file (through symbolic links), else an IoError "<what> '<path>' does
// not exist" or "... is a FIFO, not a regular file". A FIFO must be refused before it is opened,
// since the open would block until a writer comes; and a folder is not "missing".
Status checkInputFile(const std::string& path, const std::string& what = "file");

// A file opened for reading through zlib: gzopen reads gzip and plain files transparently, so
// every reader has one code path. Closes on destruction.
class GzInput {
 public:
  static Result<GzInput> open(const std::string& path);
  GzInput(GzInput&& other) noexcept;
  GzInput& operator=(GzInput&& other) noexcept;
  GzInput(const GzInput&) = delete;
  GzInput& operator=(const GzInput&) = delete;
  ~GzInput();

  // True when the file is gzip-compressed (not read transparently as plain bytes).
  bool compressed() const;
  // Reads up to `count` bytes into `dst`; returns the bytes read (less only at end of file)
  // or an InvalidFile error carrying zlib's message for corrupt compressed data.
  Result<size_t> read(void* dst, size_t count);
  // Skips forward to an absolute uncompressed offset by reading (works for gzip streams too).
  // Fails with "file ends after N bytes" if the stream is shorter than the offset.
  Status skipTo(uint64_t offset);
  // Reads exactly `count` bytes in bounded chunks into a buffer that grows only as data
  // actually arrives, so a header claiming terabytes fails at the real end of the file
  // ("file ends after N of M bytes") before anything near the claimed size is allocated.
  Result<std::vector<uint8_t>> readExactly(uint64_t count, const std::string& what);
  // gzip files: reads on to the end of the stream, because zlib checks a member's trailer
  // (CRC-32 and length of the uncompressed data) only when it reaches it; a reader that stops
  // once it has its bytes would take a damaged file for a good one. A trailer that does not
  // match, a missing one, or more than maxTrailingBytes after position() (too much to read just
  // to reach the trailer) is an InvalidFile error naming the path. Plain files: nothing to do.
  Status verifyGzipEnd(uint64_t maxTrailingBytes, const std::string& what);
  uint64_t position() const { return position_; }
  const std::string& path() const { return path_; }

 private:
  GzInput() = default;
  void* file_ = nullptr;  // gzFile, kept opaque so that zlib.h stays out of this header
  std::string path_;
  uint64_t position_ = 0;
};

// Writes `path` atomically through zlib: data goes to a temporary file beside the target that
// is renamed onto it only by commit() (output_file.h: the rule for links, devices, FIFOs and
// folders). Destroying an uncommitted AtomicFile removes the temporary, so a failed write never
// leaves a partial file that looks valid.
class AtomicFile {
 public:
  // `gzipLevel` 0 writes plain bytes, 1..9 gzip-compresses.
  static Result<AtomicFile> create(const std::string& path, int gzipLevel);
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  Status write(const void* data, size_t count);
  Status commit();
  const std::string& tempPath() const { return out_.tempPath(); }

 private:
  explicit AtomicFile(OutputFile out) : out_(std::move(out)) {}
  void close();
  OutputFile out_;
  void* file_ = nullptr;  // gzFile
};

// Reverses the byte order of `count` elements of `elementBytes` bytes each, in place.
void swapBytes(void* data, size_t elementBytes, size_t count);
bool hostIsLittleEndian();

// Formats a double with enough digits to identify it ("0.625", "1e+300", "nan").
std::string formatNumber(double value);

}  // namespace af::io

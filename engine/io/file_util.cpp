#include "io/file_util.h"
#include "core/read_faults.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>

namespace af::io {

namespace fs = std::filesystem;

namespace {
// 4 MiB: large enough that zlib's per-call overhead vanishes, small enough that a file which
// ends early costs at most one chunk beyond what it really holds.
constexpr size_t kChunkBytes = size_t(4) << 20;

std::string errnoText() { return std::strerror(errno); }

// zlib's own words for the stream's state, without the path it puts in front (ours names it).
std::string zlibMessage(gzFile f, int* code) {
  const char* msg = gzerror(f, code);
  std::string text = msg ? msg : "?";
  const size_t colon = text.rfind(": ");
  return colon == std::string::npos ? text : text.substr(colon + 2);
}

// What a zlib failure means for the file: a check failure says the data do not match the
// CRC-32 or length stored at the end, the rest that the compressed data are damaged.
std::string damageText(const std::string& zlib) {
  if (zlib.find("incorrect data check") != std::string::npos || zlib.find("incorrect length check") != std::string::npos)
    return "the data do not match the CRC-32 and length in its gzip trailer (zlib: " + zlib + "); the file is damaged";
  return "corrupt compressed data (zlib: " + zlib + ")";
}
}  // namespace

bool hasSuffix(const std::string& path, const std::string& suffix) {
  if (path.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), path.rbegin(), [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
  });
}

Result<uint64_t> fileSizeBytes(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return makeError(ErrorCode::IoError, "'" + path + "': cannot get file size: " + ec.message());
  return uint64_t(size);
}

bool isDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

bool isRegularFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

namespace {
std::string kindText(fs::file_type type, const std::error_code& ec) {
  switch (type) {
    case fs::file_type::not_found: return "nothing";
    case fs::file_type::regular: return "a regular file";
    case fs::file_type::directory: return "a directory";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    default: return ec ? "not accessible (" + ec.message() + ")" : "of an unknown file type";
  }
}
}  // namespace

Status checkFileNameText(const std::string& name, const std::string& what) {
  const size_t nul = name.find('\0');
  if (nul == std::string::npos) return {};
  std::string shown;
  for (char c : name) shown += c == '\0' ? std::string("\\u0000") : std::string(1, c);
  return makeError(ErrorCode::InvalidFile, what + ": file name \"" + shown + "\" holds a NUL character (at " +
                                               std::to_string(nul) + "); a file name cannot");
}

std::string fileKindText(const std::string& path) {
  std::error_code ec;
  const fs::file_type type = fs::symlink_status(path, ec).type();
  return kindText(type, ec);
}

Status checkInputFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_type type = fs::status(path, ec).type();  // follows links: a link to a file is a file
  if (type == fs::file_type::regular) return {};
  std::error_code linkEc;
  const bool link = fs::symlink_status(path, linkEc).type() == fs::file_type::symlink;
  const std::string head = what + " '" + path + "' ";
  if (type == fs::file_type::not_found)
    return makeError(ErrorCode::IoError, head + (link ? "is a symbolic link to nothing" : "does not exist"));
  return makeError(ErrorCode::IoError,
                   head + "is " + (link ? "a symbolic link to " : "") + kindText(type, ec) + ", not a regular file");
}

// ---- GzInput ----

Result<GzInput> GzInput::open(const std::string& path) {
  AF_TRY(checkInputFile(path));
  errno = 0;
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return makeError(ErrorCode::IoError, "cannot open '" + path + "': " + errnoText());
  GzInput in;
  in.file_ = f;
  in.path_ = path;
  return in;
}

GzInput::GzInput(GzInput&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)), path_(std::move(other.path_)), position_(other.position_) {}

GzInput& GzInput::operator=(GzInput&& other) noexcept {
  if (this != &other) {
    if (file_) gzclose(static_cast<gzFile>(file_));
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
    position_ = other.position_;
  }
  return *this;
}

GzInput::~GzInput() {
  if (file_) gzclose(static_cast<gzFile>(file_));
}

bool GzInput::compressed() const { return file_ && gzdirect(static_cast<gzFile>(file_)) == 0; }

Result<size_t> GzInput::read(void* dst, size_t count) {
  if (auto fault = checkInjectedReadFault(path_); !fault.ok()) return fault.error();
  gzFile f = static_cast<gzFile>(file_);
  size_t total = 0;
  auto* out = static_cast<uint8_t*>(dst);
  while (total < count) {
    // gzread takes an unsigned count; stay far below its limit.
    const unsigned ask = unsigned(std::min<size_t>(count - total, kChunkBytes));
    const int got = gzread(f, out + total, ask);
    if (got < 0) {
      int code = 0;
      return makeError(ErrorCode::InvalidFile, "'" + path_ + "': after " + std::to_string(position_ + total) +
                                                   " bytes, " + damageText(zlibMessage(f, &code)));
    }
    if (got == 0) break;
    total += size_t(got);
  }
  position_ += total;
  return total;
}

Status GzInput::skipTo(uint64_t offset) {
  if (offset < position_)
    return makeError(ErrorCode::InvalidArgument, "'" + path_ + "': cannot seek backwards");
  std::vector<uint8_t> scratch(size_t(std::min<uint64_t>(offset - position_, kChunkBytes)));
  while (position_ < offset) {
    const size_t want = size_t(std::min<uint64_t>(offset - position_, scratch.size()));
    AF_ASSIGN(const size_t got, read(scratch.data(), want));
    if (got < want)
      return makeError(ErrorCode::InvalidFile, "'" + path_ + "': file ends after " + std::to_string(position_) +
                                                   " bytes, before the data offset " + std::to_string(offset));
  }
  return {};
}

Result<std::vector<uint8_t>> GzInput::readExactly(uint64_t count, const std::string& what) {
  std::vector<uint8_t> buffer;
  const uint64_t start = position_;
  while (uint64_t(buffer.size()) < count) {
    const size_t want = size_t(std::min<uint64_t>(count - buffer.size(), kChunkBytes));
    const size_t old = buffer.size();
    buffer.resize(old + want);  // grows geometrically, driven by data that really arrived
    AF_ASSIGN(const size_t got, read(buffer.data() + old, want));
    buffer.resize(old + got);
    if (got < want)
      return makeError(ErrorCode::InvalidFile,
                       "'" + path_ + "': file ends after " + std::to_string(buffer.size()) + " of " +
                           std::to_string(count) + " bytes of " + what + " (starting at byte " +
                           std::to_string(start) + ")");
  }
  return buffer;
}

Status GzInput::verifyGzipEnd(uint64_t maxTrailingBytes, const std::string& what) {
  if (!compressed()) return {};
  gzFile f = static_cast<gzFile>(file_);
  std::vector<uint8_t> scratch(64 << 10);
  const uint64_t end = position_;
  uint64_t trailing = 0;
  for (;;) {
    const int got = gzread(f, scratch.data(), unsigned(scratch.size()));
    int code = Z_OK;
    if (got < 0)
      return makeError(ErrorCode::InvalidFile, "'" + path_ + "': after the " + what + ", " + damageText(zlibMessage(f, &code)));
    if (got == 0) {
      // A stream cut before its trailer reads like a complete one; only gzerror tells.
      const std::string zlib = zlibMessage(f, &code);
      if (code == Z_BUF_ERROR)
        return makeError(ErrorCode::InvalidFile, "'" + path_ + "': the file ends before its gzip trailer (zlib: " + zlib +
                                                     "): it is truncated, its data cannot be checked");
      return {};
    }
    trailing += uint64_t(got);
    if (trailing > maxTrailingBytes)
      return makeError(ErrorCode::InvalidFile, "'" + path_ + "': more than " + std::to_string(maxTrailingBytes) +
                                                   " bytes follow the " + what + " (which end at byte " +
                                                   std::to_string(end) + "); the gzip trailer is not checked that far");
  }
}

// ---- AtomicFile ----

Result<AtomicFile> AtomicFile::create(const std::string& path, int gzipLevel) {
  AF_ASSIGN(OutputFile target, OutputFile::begin(path));
  AtomicFile out(std::move(target));
  // "T" asks zlib for transparent (uncompressed) writing, so plain and gzip share one path.
  std::string mode = "wbT";
  if (gzipLevel > 0) mode = std::string("wb") + char('0' + std::clamp(gzipLevel, 1, 9));
  errno = 0;
  gzFile f = gzopen(out.tempPath().c_str(), mode.c_str());
  if (!f) return makeError(ErrorCode::IoError, "cannot create '" + out.tempPath() + "': " + errnoText());
  out.file_ = f;
  return out;
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : out_(std::move(other.out_)), file_(std::exchange(other.file_, nullptr)) {}

AtomicFile::~AtomicFile() { close(); }

void AtomicFile::close() {
  if (file_) gzclose(static_cast<gzFile>(file_));
  file_ = nullptr;
}

Status AtomicFile::write(const void* data, size_t count) {
  if (!file_) return makeError(ErrorCode::IoError, "'" + out_.path() + "': write after close");
  const auto* p = static_cast<const uint8_t*>(data);
  while (count > 0) {
    const unsigned n = unsigned(std::min<size_t>(count, kChunkBytes));
    if (gzwrite(static_cast<gzFile>(file_), p, n) != int(n)) {
      int code = 0;
      const char* msg = gzerror(static_cast<gzFile>(file_), &code);
      return makeError(ErrorCode::IoError, "writing '" + out_.tempPath() + "' failed: " +
                                               (code == Z_ERRNO ? errnoText() : std::string(msg ? msg : "?")));
    }
    p += n;
    count -= n;
  }
  return {};
}

Status AtomicFile::commit() {
  if (!file_) return makeError(ErrorCode::IoError, "'" + out_.path() + "': commit after close");
  const int rc = gzclose(static_cast<gzFile>(file_));
  file_ = nullptr;
  if (rc != Z_OK) {
    out_.discard();
    return makeError(ErrorCode::IoError, "closing '" + out_.tempPath() + "' failed (disk full?)");
  }
  return out_.commit();
}

// ---- bytes and numbers ----

void swapBytes(void* data, size_t elementBytes, size_t count) {
  auto* p = static_cast<uint8_t*>(data);
  for (size_t i = 0; i < count; ++i, p += elementBytes) std::reverse(p, p + elementBytes);
}

bool hostIsLittleEndian() {
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

std::string formatNumber(double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  // Prefer the shortest form that reads back identically ("0.625" rather than 0.62500000000000000),
  // without an exponent for everyday magnitudes ("10", not "1e+01").
  const double magnitude = std::abs(value);
  const bool allowExponent = magnitude != 0.0 && (magnitude >= 1e15 || magnitude < 1e-4);
  for (int precision = 1; precision <= 17; ++precision) {
    char shortBuf[64];
    std::snprintf(shortBuf, sizeof(shortBuf), "%.*g", precision, value);
    if (!allowExponent && std::isfinite(value) && std::strchr(shortBuf, 'e')) continue;
    if (std::strtod(shortBuf, nullptr) == value || !std::isfinite(value)) return shortBuf;
  }
  return buf;
}

}  // namespace af::io

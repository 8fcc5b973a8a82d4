#include "io/parser_protocol.h"

#include <algorithm>
#include <cstring>
#include <vector>

namespace af::io {

namespace {

constexpr uint64_t kVolumeHeaderBytes = 3 * 8 + 1 + 16 * 8 + 2 * 8;
// The voxel buffer starts at this and at most doubles per step: it never exceeds twice the
// bytes that have arrived, plus this.
constexpr uint64_t kFirstVoxelChunk = uint64_t(1) << 20;

template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
T take(const char*& p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  p += sizeof v;
  return v;
}

// Decodes the 'V' header, then reads the 'B' payload whose length must match the dims exactly.
Result<Volume> receiveVolume(MessageSource& source, const std::string& what, uint64_t headerBytes) {
  if (headerBytes != kVolumeHeaderBytes) return malformedDicom(what, "bad volume header from the parser process");
  char buf[kVolumeHeaderBytes];
  AF_TRY(source.readPayload(buf, headerBytes));
  const char* p = buf;
  Dims3 dims;
  dims.x = take<int64_t>(p);
  dims.y = take<int64_t>(p);
  dims.z = take<int64_t>(p);
  const uint8_t typeCode = take<uint8_t>(p);
  Mat4 worldFromVoxel(1.0);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) worldFromVoxel[c][r] = take<double>(p);
  const double slope = take<double>(p);
  const double intercept = take<double>(p);
  // The whole description is checked before a voxel byte is read.
  if (auto valid = Volume::validateDescription(dims, worldFromVoxel, slope, intercept); !valid.ok())
    return valid.error().withContext("'" + what + "'");
  if (typeCode > uint8_t(VoxelType::Float32)) return malformedDicom(what, "bad voxel type from the parser process");
  const VoxelType type = VoxelType(typeCode);
  char tag = 0;
  uint64_t bytes = 0;
  AF_ASSIGN(const bool more, source.nextHeader(tag, bytes));
  if (!more || tag != 'B' || bytes != uint64_t(dims.count()) * voxelTypeSize(type))
    return malformedDicom(what, "voxel data from the parser process does not match its dims");
  std::vector<uint8_t> voxels;
  while (voxels.size() < bytes) {
    const uint64_t have = voxels.size();
    const uint64_t step = std::min(bytes - have, std::max(kFirstVoxelChunk, have));
    voxels.reserve(size_t(have + step));  // exactly: resize alone would double the capacity
    voxels.resize(size_t(have + step));
    AF_TRY(source.readPayload(voxels.data() + have, step));
  }
  auto volume = Volume::adopt(dims, type, worldFromVoxel, slope, intercept, std::move(voxels));
  if (!volume.ok()) return volume.error().withContext("'" + what + "'");
  return volume;
}

}  // namespace

Error malformedDicom(const std::string& what, const std::string& problem) {
  return makeError(ErrorCode::InvalidFile, "'" + what + "': malformed DICOM: " + problem);
}

std::string volumeHeaderPayload(const Volume& v) {
  std::string header;
  put(header, v.dims().x);
  put(header, v.dims().y);
  put(header, v.dims().z);
  put(header, uint8_t(v.type()));
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) put(header, double(v.worldFromVoxel()[c][r]));
  put(header, v.rescaleSlope());
  put(header, v.rescaleIntercept());
  return header;
}

std::string errorPayload(const Error& e) {
  std::string payload;
  put(payload, int32_t(e.code));
  return payload + e.message;
}

std::string framedMessage(char tag, const std::string& payload) {
  std::string out(1, tag);
  for (int i = 0; i < 8; ++i) out += char((uint64_t(payload.size()) >> (8 * i)) & 0xff);
  return out + payload;
}

Result<bool> ByteMessageSource::nextHeader(char& tag, uint64_t& bytes) {
  if (at_ == size_) return false;
  if (size_ - at_ < 9) return makeError(ErrorCode::IoError, "parser message cut off in its header");
  tag = char(data_[at_]);
  bytes = 0;
  for (int i = 0; i < 8; ++i) bytes |= uint64_t(data_[at_ + 1 + size_t(i)]) << (8 * i);
  at_ += 9;
  return true;
}

Status ByteMessageSource::readPayload(void* dst, uint64_t bytes) {
  if (bytes > size_ - at_) return makeError(ErrorCode::IoError, "parser message cut off in its payload");
  std::memcpy(dst, data_ + at_, size_t(bytes));
  at_ += size_t(bytes);
  return {};
}

ParserAnswer readParserAnswer(MessageSource& source, const std::string& what,
                              const std::function<void(const std::string&)>& log) {
  ParserAnswer a;
  a.lastFile = what;
  while (!a.answer && !a.protocolError) {
    char tag = 0;
    uint64_t bytes = 0;
    auto header = source.nextHeader(tag, bytes);
    if (!header.ok()) {
      a.protocolError = header.error();
      break;
    }
    if (!header.value()) break;  // end of stream without an answer: the exit status says why
    if (tag == 'V') {
      auto volume = receiveVolume(source, what, bytes);
      if (!volume.ok()) a.protocolError = volume.error();
      else a.answer = std::move(volume);
      break;
    }
    if ((tag != 'F' && tag != 'N' && tag != 'E') || bytes > kMaxParserTextMessage || (tag == 'E' && bytes < 4)) {
      a.protocolError = malformedDicom(what, "unexpected message from the parser process");
      break;
    }
    std::string text(size_t(bytes), '\0');
    if (auto s = source.readPayload(text.data(), bytes); !s.ok()) {
      a.protocolError = s.error();
      break;
    }
    if (tag == 'F') {
      a.lastFile = text;
    } else if (tag == 'N') {
      log(text);
    } else {
      int32_t code = 0;
      std::memcpy(&code, text.data(), 4);
      if (code < 0 || code > int32_t(ErrorCode::Cancelled)) code = int32_t(ErrorCode::InvalidFile);
      a.answer = Result<Volume>(makeError(ErrorCode(code), text.substr(4)));
    }
  }
  return a;
}

}  // namespace af::io

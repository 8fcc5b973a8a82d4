// The parent's decoder of the DICOM parser child's answer (io/parser_protocol.h): round trips of
// a volume and of an error, and every malformed stream refused with a message, without
// allocating for what a header claims.
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "io/parser_protocol.h"
#include "unit/io/alloc_probe.h"

using namespace af;
using namespace af::io;

namespace {

Volume smallVolume() {
  Mat4 m = Volume::axisAlignedWorldFromVoxel(Vec3(0.5, 0.6, 2.0), Vec3(-10.0, 20.0, 1e5));
  m[0][1] = 0.1;  // a sheared column survives the trip too
  auto v = Volume::create(Dims3{3, 2, 4}, VoxelType::Int16, m, 2.5, -1024.0);
  REQUIRE(v.ok());
  for (size_t i = 0; i < v->bytes().size(); ++i) v->bytes()[i] = uint8_t(i * 7 + 1);
  return std::move(v).value();
}

std::string volumeAnswer(const Volume& v) {
  return framedMessage('V', volumeHeaderPayload(v)) +
         framedMessage('B', std::string(v.bytes().begin(), v.bytes().end()));
}

ParserAnswer decode(const std::string& stream, std::vector<std::string>* logged = nullptr) {
  ByteMessageSource source(stream.data(), stream.size());
  return readParserAnswer(source, "/series", [&](const std::string& line) {
    if (logged) logged->push_back(line);
  });
}

// The header of a volume with these dims, the voxel bytes to follow (if any) left out.
std::string claimedVolumeHeader(Dims3 dims, VoxelType type) {
  Volume v = smallVolume();
  std::string header = volumeHeaderPayload(v);
  std::memcpy(header.data(), &dims.x, 8);
  std::memcpy(header.data() + 8, &dims.y, 8);
  std::memcpy(header.data() + 16, &dims.z, 8);
  header[24] = char(type);
  return header;
}

std::string protocolErrorOf(const std::string& stream) {
  const ParserAnswer a = decode(stream);
  CHECK_FALSE(a.answer.has_value());
  REQUIRE(a.protocolError.has_value());
  return a.protocolError->message;
}

}  // namespace

TEST_CASE("parser protocol: a volume comes through exactly, after file and log messages", "[io][dicom]") {
  const Volume v = smallVolume();
  std::vector<std::string> logged;
  const ParserAnswer a = decode(framedMessage('F', "/series/IM1.dcm") + framedMessage('N', "slice gap 2.0 mm") +
                                    framedMessage('F', "/series/IM2.dcm") + volumeAnswer(v),
                                &logged);
  REQUIRE_FALSE(a.protocolError.has_value());
  REQUIRE(a.answer.has_value());
  REQUIRE(a.answer->ok());
  const Volume& got = a.answer->value();
  CHECK(got.dims() == v.dims());
  CHECK(got.type() == v.type());
  CHECK(got.worldFromVoxel() == v.worldFromVoxel());
  CHECK(got.rescaleSlope() == 2.5);
  CHECK(got.rescaleIntercept() == -1024.0);
  CHECK(got.bytes() == v.bytes());
  CHECK(a.lastFile == "/series/IM2.dcm");
  CHECK(logged == std::vector<std::string>{"slice gap 2.0 mm"});
}

TEST_CASE("parser protocol: an error answer keeps its code and message", "[io][dicom]") {
  const ParserAnswer a = decode(framedMessage('E', errorPayload(makeError(ErrorCode::IoError, "cannot read IM3"))));
  REQUIRE(a.answer.has_value());
  REQUIRE_FALSE(a.answer->ok());
  CHECK(a.answer->error().code == ErrorCode::IoError);
  CHECK(a.answer->error().message == "cannot read IM3");
  // A code outside the enumeration becomes InvalidFile.
  std::string payload = errorPayload(makeError(ErrorCode::IoError, "x"));
  const int32_t bogus = 1000;
  std::memcpy(payload.data(), &bogus, 4);
  const ParserAnswer b = decode(framedMessage('E', payload));
  REQUIRE(b.answer.has_value());
  CHECK(b.answer->error().code == ErrorCode::InvalidFile);
}

TEST_CASE("parser protocol: an empty stream or one without an answer is neither answer nor protocol error",
          "[io][dicom]") {
  for (const std::string& stream : {std::string(), framedMessage('F', "/series/IM1.dcm")}) {
    const ParserAnswer a = decode(stream);
    CHECK_FALSE(a.answer.has_value());
    CHECK_FALSE(a.protocolError.has_value());  // the caller reports the child's exit status instead
  }
  CHECK(decode(framedMessage('F', "/series/IM1.dcm")).lastFile == "/series/IM1.dcm");
}

TEST_CASE("parser protocol: malformed streams are refused with a message naming the problem", "[io][dicom]") {
  const Volume v = smallVolume();
  const std::string whole = volumeAnswer(v);
  CHECK(protocolErrorOf(whole.substr(0, 5)).find("cut off in its header") != std::string::npos);
  CHECK(protocolErrorOf(whole.substr(0, whole.size() - 1)).find("cut off in its payload") != std::string::npos);
  CHECK(protocolErrorOf(framedMessage('Q', "?")).find("unexpected message") != std::string::npos);
  CHECK(protocolErrorOf(framedMessage('E', "ab")).find("unexpected message") != std::string::npos);
  CHECK(protocolErrorOf(framedMessage('N', std::string(kMaxParserTextMessage + 1, 'x'))).find("unexpected message") !=
        std::string::npos);
  CHECK(protocolErrorOf(framedMessage('V', "short")).find("bad volume header") != std::string::npos);
  // Voxel bytes that do not match the dims, or missing.
  CHECK(protocolErrorOf(framedMessage('V', volumeHeaderPayload(v)) + framedMessage('B', "abc"))
            .find("does not match its dims") != std::string::npos);
  CHECK(protocolErrorOf(framedMessage('V', volumeHeaderPayload(v))).find("does not match its dims") !=
        std::string::npos);
  // Dims, voxel type, matrix and rescale go through the engine's own checks.
  CHECK(protocolErrorOf(framedMessage('V', claimedVolumeHeader(Dims3{0, 2, 4}, VoxelType::Int16))).find("dimension 0") !=
        std::string::npos);
  CHECK(protocolErrorOf(framedMessage('V', claimedVolumeHeader(Dims3{3, 2, 4}, VoxelType(200)))).find("voxel type") !=
        std::string::npos);
  std::string nanMatrix = volumeHeaderPayload(v);
  const double nan = std::nan("");
  std::memcpy(nanMatrix.data() + 25, &nan, 8);
  CHECK_FALSE(protocolErrorOf(framedMessage('V', nanMatrix) +
                              framedMessage('B', std::string(v.bytes().begin(), v.bytes().end())))
                  .empty());
  std::string zeroSlope = volumeHeaderPayload(v);
  const double zero = 0.0;
  std::memcpy(zeroSlope.data() + 25 + 128, &zero, 8);
  CHECK(protocolErrorOf(framedMessage('V', zeroSlope) + framedMessage('B', std::string(v.bytes().begin(), v.bytes().end())))
            .find("rescale slope") != std::string::npos);
  // A bad description is refused before its voxels are read: no 'B' message is needed to say so.
  CHECK(protocolErrorOf(framedMessage('V', zeroSlope)).find("rescale slope") != std::string::npos);
  CHECK_FALSE(protocolErrorOf(framedMessage('V', nanMatrix)).empty());
}

TEST_CASE("parser protocol: a header claiming a huge volume allocates only for the bytes that arrive", "[io][dicom]") {
  // 2^31 voxels of float32 (8 GiB, the largest volume the engine accepts) claimed, 4 KiB sent.
  const Dims3 dims{2048, 1024, 1024};
  std::string stream = framedMessage('V', claimedVolumeHeader(dims, VoxelType::Float32));
  const uint64_t claimed = uint64_t(dims.count()) * 4;
  stream += 'B';
  for (int i = 0; i < 8; ++i) stream += char((claimed >> (8 * i)) & 0xff);
  stream += std::string(4096, '\x7f');
  test::resetLargestAllocation();
  const std::string message = protocolErrorOf(stream);
  CHECK(message.find("cut off in its payload") != std::string::npos);
  CHECK(test::largestAllocation() <= (size_t(1) << 20) + 4096);  // the first 1 MiB chunk, not 8 GiB
}

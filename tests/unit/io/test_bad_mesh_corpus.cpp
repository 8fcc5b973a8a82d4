// tests/data/bad_mesh and bad_frames: PLY files and frames that must be refused by readPly with a Result error naming the
// file (no exception, no crash) and without allocating what the header claims. The first came
// from the fuzzer (fuzz_ply): a vertex count that overflows size_t made the reader size a vector
// by SIZE_MAX, which threw out of readPly.
#include <catch2/catch.hpp>

#include <map>

#include "io/image_io.h"
#include "io/mesh_io.h"
#include "support/test_paths.h"
#include "unit/io/alloc_probe.h"

using namespace af;

namespace {
// A reader's Result for one bad file: no exception, an InvalidFile error naming the file and
// holding `fragment`.
template <typename T, typename Read>
void requireRefused(const std::string& name, const std::string& path, Read read, const std::string& fragment) {
  Result<T> r = makeError(ErrorCode::InvalidArgument, "not run");
  REQUIRE_NOTHROW(r = read(path));
  INFO(name << ": " << (r.ok() ? std::string("read") : r.error().message));
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::InvalidFile);
  CHECK(r.error().message.find(path) != std::string::npos);
  CHECK(r.error().message.find(fragment) != std::string::npos);
}
}  // namespace

TEST_CASE("every bad PLY is refused with a message naming it, without big allocations", "[io][corpus][mesh]") {
  const std::map<std::string, std::string> expected = {
      {"ply_fuzz_count_overflow.ply", "is not a number"},
      {"ply_vertex_count_exceeds_file.ply", "header claims 1000000000 vertices and 1 faces, more than the 49 bytes"},
      {"ply_face_count_exceeds_file.ply", "header claims 3 vertices and 400000000 faces"},
  };
  for (const auto& [name, fragment] : expected) {
    const std::string path = test::testDataDir() + "/bad_mesh/" + name;
    test::resetLargestAllocation();
    requireRefused<Mesh>(name, path, [](const std::string& p) { return io::readPly(p); }, fragment);
    CHECK(test::largestAllocation() < (size_t(1) << 20));
  }
}

TEST_CASE("frames without a PNG or TIFF signature are refused before any decoder sees them", "[io][corpus][frames]") {
  // frame_fuzz_gdcm_abort.png came from fuzz_frames, byte for byte: OpenCV chose its GDCM
  // decoder by content and GDCM's assert killed the process.
  for (const char* name : {"frame_fuzz_gdcm_abort.png", "frame_text.png"}) {
    const std::string path = test::testDataDir() + "/bad_frames/" + name;
    requireRefused<Image>(name, path, [](const std::string& p) { return io::readImage(p); }, "not a PNG or TIFF file");
  }
}

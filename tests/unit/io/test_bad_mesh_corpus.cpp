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
      // Its garbage header line, which the reader used to skip, is now refused first; the count
      // overflow it was kept for is ply_vertex_count_overflow.ply below.
      {"ply_fuzz_count_overflow.ply", "unknown header line '&ft ma.1'"},
      {"ply_vertex_count_exceeds_file.ply", "header claims 1000000000 vertices and 1 faces, more than the 49 bytes"},
      {"ply_face_count_exceeds_file.ply", "header claims 3 vertices and 400000000 faces"},
      // Issue 18: what the reader used to pass without understanding it.
      {"ply_face_property_not_list.ply", "face property 'property int vertex_indices' is not a vertex index list"},
      {"ply_face_before_vertex.ply", "unexpected element 'element face 1'"},
      {"ply_format_two_formats.ply", "only 'format binary_little_endian 1.0' is read"},
      {"ply_two_format_lines.ply", "a second format line"},
      {"ply_normal_nan.ply", "the normal of vertex 0 (nan, 0, 1) is not finite"},
      {"ply_normal_inf.ply", "the normal of vertex 0 (0, inf, 1) is not finite"},
      {"ply_vertex_property_uchar.ply", "vertex property 'property uchar x' is not 'property float|double"},
      {"ply_unknown_vertex_property.ply", "unknown vertex property 'property float w'"},
      {"ply_duplicate_property.ply", "vertex property 'x' is declared twice"},
      {"ply_bytes_after_faces.ply", "4 bytes follow the last face"},
      {"ply_quad_face.ply", "face 0 has 4 vertices, not 3"},
      {"ply_vertex_count_overflow.ply", "element count in 'element vertex 99999999999999999999999' is not a number"},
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

// readPly places every vertex property by its name and decodes it by its declared type: a header
// listing y before x used to load a left-right mirrored vessel tree (issue 18). The refusals of
// what the reader does not understand are in the bad_mesh corpus (test_bad_mesh_corpus.cpp).
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "io/mesh_io.h"
#include "support/test_paths.h"

using namespace af;

namespace {

struct Property {
  std::string type, name;
};

// A binary little-endian PLY of the triangle (0,0,0) (1,2,3) (4,5,6), normals (0,0,1), with the
// vertex properties in the given order and types.
std::string plyBytes(const std::vector<Property>& props, const std::string& eol = "\n") {
  std::string h = "ply" + eol + "format binary_little_endian 1.0" + eol + "comment made by test_ply_reader" + eol +
                  "element vertex 3" + eol;
  for (const Property& p : props) h += "property " + p.type + " " + p.name + eol;
  h += "element face 1" + eol + "property list uchar int vertex_indices" + eol + "end_header\n";
  const double xyz[3][3] = {{0, 0, 0}, {1, 2, 3}, {4, 5, 6}};
  for (const auto& v : xyz)
    for (const Property& p : props) {
      const double value = p.name == "x" ? v[0] : p.name == "y" ? v[1] : p.name == "z" ? v[2] : p.name == "nz" ? 1.0 : 0.0;
      if (p.type == "double" || p.type == "float64") {
        h.append(reinterpret_cast<const char*>(&value), 8);
      } else {
        const float f = float(value);
        h.append(reinterpret_cast<const char*>(&f), 4);
      }
    }
  const uint8_t three = 3;
  const int32_t idx[3] = {0, 1, 2};
  h.append(reinterpret_cast<const char*>(&three), 1);
  h.append(reinterpret_cast<const char*>(idx), 12);
  return h;
}

Mesh readBytes(const std::string& bytes) {
  const std::string path = test::makeTempDir("ply-order") + "/m.ply";
  std::ofstream(path, std::ios::binary) << bytes;
  auto m = io::readPly(path);
  INFO((m.ok() ? "" : m.error().message));
  REQUIRE(m.ok());
  return std::move(m).value();
}

void requireTriangle(const Mesh& m, bool normals) {
  REQUIRE(m.vertexCount() == 3);
  CHECK(m.positionsMm[1] == glm::vec3(1, 2, 3));
  CHECK(m.positionsMm[2] == glm::vec3(4, 5, 6));
  REQUIRE(m.hasNormals() == normals);
  if (normals) CHECK(m.normals[2] == glm::vec3(0, 0, 1));
  CHECK(m.indices == std::vector<uint32_t>{0, 1, 2});
}

}  // namespace

TEST_CASE("PLY vertex properties are placed by name, whatever their order", "[io][ply]") {
  // y before x: the old reader took the first float for x and mirrored the mesh.
  requireTriangle(readBytes(plyBytes({{"float", "y"}, {"float", "x"}, {"float", "z"}})), false);
  requireTriangle(readBytes(plyBytes({{"float", "nz"}, {"float", "z"}, {"float", "nx"}, {"float", "y"}, {"float", "ny"},
                                      {"float", "x"}})),
                  true);
}

TEST_CASE("PLY vertex properties are decoded by their type: float and double", "[io][ply]") {
  requireTriangle(readBytes(plyBytes({{"double", "x"}, {"float", "y"}, {"double", "z"}})), false);
  requireTriangle(readBytes(plyBytes({{"float32", "x"}, {"float64", "y"}, {"float", "z"}})), false);
}

TEST_CASE("a PLY header with CRLF line ends reads like one with LF", "[io][ply]") {
  requireTriangle(readBytes(plyBytes({{"float", "x"}, {"float", "y"}, {"float", "z"}}, "\r\n")), false);
}

TEST_CASE("PLY files written by writeMesh read back identically", "[io][ply]") {
  Mesh m;
  m.positionsMm = {{-1.5f, 2, 3}, {4, -5, 6.25f}, {7, 8, -9}};
  m.normals = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}};
  m.indices = {0, 2, 1};
  const std::string path = test::makeTempDir("ply-roundtrip") + "/m.ply";
  REQUIRE(io::writeMesh(m, path).ok());
  const auto back = io::readPly(path);
  REQUIRE(back.ok());
  CHECK(identicalMeshes(*back, m));
}

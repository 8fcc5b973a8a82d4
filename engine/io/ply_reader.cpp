// readPly (mesh_io.h): binary little-endian PLY read by property name and type.
//
// The reader used to assume the layout its own writer produces: a header listing y before x
// loaded a mirrored vessel tree (a left-right flip is a clinical hazard), and a face property
// that was no list, elements out of order or a format line naming two formats passed too. Now
// each vertex property is placed by its name and decoded by its declared type, and anything
// the reader does not understand (another element, property or format, extra words, bytes
// after the last face) is refused with the header line or the byte count named.
#include "io/mesh_io.h"
#include "core/read_faults.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/file_util.h"

namespace af::io {

static_assert(std::endian::native == std::endian::little, "the binary PLY reader assumes a little-endian host");

namespace {

constexpr const char* kFields[6] = {"x", "y", "z", "nx", "ny", "nz"};

struct VertexProperty {
  int field;     // index into kFields
  int bytes;     // 4 (float) or 8 (double)
  size_t offset; // within one vertex record
};

struct PlyLayout {
  size_t vertices = 0, faces = 0;
  std::vector<VertexProperty> vertex;
  size_t vertexBytes = 0;
  bool haveFaceList = false;
  bool normals = false;
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream s(line);  // '\r' of a CRLF header counts as white space here
  std::vector<std::string> out;
  for (std::string w; s >> w;) out.push_back(w);
  return out;
}

int floatBytes(const std::string& type) {
  if (type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

Result<PlyLayout> readHeader(std::istream& f, const std::string& path) {
  auto bad = [&](const std::string& why) { return makeError(ErrorCode::InvalidFile, "'" + path + "': " + why); };
  std::string line;
  if (!std::getline(f, line) || words(line) != std::vector<std::string>{"ply"}) return bad("not a PLY file");
  PlyLayout l;
  bool format = false, sawVertex = false, sawFace = false, ended = false;
  enum { None, Vertex, Face } element = None;
  while (std::getline(f, line)) {
    const std::vector<std::string> w = words(line);
    std::string quoted = "'";
    quoted.append(line, 0, 80).append("'");
    if (w.empty()) return bad("empty header line");
    if (w[0] == "end_header" && w.size() == 1) {
      ended = true;
      break;
    }
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (format) return bad("a second format line " + quoted);
      if (w.size() != 3 || w[1] != "binary_little_endian" || w[2] != "1.0")
        return bad("format line " + quoted + ": only 'format binary_little_endian 1.0' is read");
      format = true;
    } else if (w[0] == "element") {
      size_t count = 0;
      // A count that is not a number or overflows size_t fails the stream (and would read as
      // SIZE_MAX): refuse it rather than size anything by it.
      std::istringstream s(line);
      std::string skip, what;
      if (!(s >> skip >> what >> count) || w.size() != 3)
        return bad("element count in " + quoted + " is not a number");
      if (w[1] == "vertex" && !sawVertex && !sawFace) {
        element = Vertex, sawVertex = true, l.vertices = count;
      } else if (w[1] == "face" && sawVertex && !sawFace) {
        element = Face, sawFace = true, l.faces = count;
      } else {
        return bad("unexpected element " + quoted + " (expected 'element vertex N', then optionally 'element face N')");
      }
    } else if (w[0] == "property") {
      if (element == Vertex) {
        const int bytes = w.size() == 3 ? floatBytes(w[1]) : 0;
        if (bytes == 0)
          return bad("vertex property " + quoted + " is not 'property float|double x|y|z|nx|ny|nz'");
        int field = -1;
        for (int k = 0; k < 6; ++k) field = w[2] == kFields[k] ? k : field;
        if (field < 0) return bad("unknown vertex property " + quoted + " (read: x, y, z, nx, ny, nz)");
        for (const VertexProperty& p : l.vertex)
          if (p.field == field) return bad("vertex property '" + w[2] + "' is declared twice");
        l.vertex.push_back({field, bytes, l.vertexBytes});
        l.vertexBytes += size_t(bytes);
      } else if (element == Face) {
        if (w.size() < 2 || w[1] != "list") return bad("face property " + quoted + " is not a vertex index list");
        if (l.haveFaceList) return bad("a second face property " + quoted);
        const bool countOk = w.size() == 5 && (w[2] == "uchar" || w[2] == "uint8");
        const bool indexOk = w.size() == 5 && (w[3] == "int" || w[3] == "uint" || w[3] == "int32" || w[3] == "uint32");
        if (!countOk || !indexOk || (w[4] != "vertex_indices" && w[4] != "vertex_index"))
          return bad("unsupported face list " + quoted + " (read: 'property list uchar int|uint vertex_indices')");
        l.haveFaceList = true;
      } else {
        return bad("property " + quoted + " before any element");
      }
    } else {
      return bad("unknown header line " + quoted);
    }
  }
  if (!ended) return bad("the header has no end_header line");
  if (!format) return bad("the header has no format line (only binary_little_endian 1.0 is read)");
  int seen[6] = {0, 0, 0, 0, 0, 0};
  for (const VertexProperty& p : l.vertex) seen[p.field] = 1;
  if (!seen[0] || !seen[1] || !seen[2]) return bad("vertices need x, y and z properties");
  const int normals = seen[3] + seen[4] + seen[5];
  if (normals != 0 && normals != 3) return bad("vertex normals need all of nx, ny and nz");
  l.normals = normals == 3;
  if (l.faces > 0 && !l.haveFaceList) return bad("faces need a vertex index list");
  return l;
}

float readValue(const uint8_t* p, int bytes) {
  if (bytes == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double d;
  std::memcpy(&d, p, 8);
  return float(d);  // out-of-range values become inf and are refused with the other non-finite ones
}

}  // namespace

Result<Mesh> readPly(const std::string& path) {
  AF_TRY(checkInputFile(path, "mesh"));
  AF_TRY(checkInjectedReadFault(path));
  std::ifstream f(path, std::ios::binary);
  if (!f) return makeError(ErrorCode::IoError, "cannot open '" + path + "'");
  auto bad = [&](const std::string& why) { return makeError(ErrorCode::InvalidFile, "'" + path + "': " + why); };
  AF_ASSIGN(const PlyLayout l, readHeader(f, path));

  // The header's counts must fit the bytes that follow it before anything is sized by them.
  const auto dataStart = f.tellg();
  f.seekg(0, std::ios::end);
  const uint64_t dataBytes = uint64_t(f.tellg() - dataStart);
  f.seekg(dataStart);
  const uint64_t faceBytes = 13;  // uchar 3 + 3 x 4-byte indices
  if (l.vertices > dataBytes / l.vertexBytes || l.faces > (dataBytes - l.vertices * l.vertexBytes) / faceBytes)
    return bad("header claims " + std::to_string(l.vertices) + " vertices and " + std::to_string(l.faces) +
               " faces, more than the " + std::to_string(dataBytes) + " bytes of data hold");
  std::vector<uint8_t> block(size_t(l.vertices * l.vertexBytes));
  f.read(reinterpret_cast<char*>(block.data()), std::streamsize(block.size()));
  Mesh m;
  m.positionsMm.resize(l.vertices);
  if (l.normals) m.normals.resize(l.vertices);
  for (size_t v = 0; v < l.vertices && f; ++v) {
    const uint8_t* record = block.data() + v * l.vertexBytes;
    for (const VertexProperty& p : l.vertex) {
      const float value = readValue(record + p.offset, p.bytes);
      if (p.field < 3) m.positionsMm[v][p.field] = value;
      else m.normals[v][p.field - 3] = value;
    }
  }
  // The rest of the file is the faces: read as it comes, so that a face of another size is
  // named as such, and whatever is left after the last one is refused.
  block.assign(size_t(dataBytes - l.vertices * l.vertexBytes), 0);
  f.read(reinterpret_cast<char*>(block.data()), std::streamsize(block.size()));
  if (!f) return bad("truncated data");
  m.indices.resize(3 * l.faces);
  size_t at = 0;
  for (size_t t = 0; t < l.faces; ++t, at += faceBytes) {
    if (at + faceBytes > block.size()) return bad("the data end inside face " + std::to_string(t));
    if (block[at] != 3) return bad("face " + std::to_string(t) + " has " + std::to_string(block[at]) + " vertices, not 3");
    std::memcpy(&m.indices[3 * t], block.data() + at + 1, 12);
  }
  if (at != block.size())
    return bad(std::to_string(block.size() - at) + " bytes follow the last face, which the header does not declare");
  if (Status s = validateMesh(m, "'" + path + "'"); !s.ok()) return makeError(ErrorCode::InvalidFile, s.error().message);
  return m;
}

}  // namespace af::io

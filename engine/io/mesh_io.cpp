#include "io/mesh_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "io/output_file.h"

namespace af::io {

static_assert(std::endian::native == std::endian::little, "binary PLY/STL writers assume a little-endian host");

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

void put(std::string& out, const void* data, size_t bytes) { out.append(static_cast<const char*>(data), bytes); }

std::string plyBytes(const Mesh& mesh) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment angiofuse mesh, world (patient RAS) millimetres\n"
    << "element vertex " << mesh.vertexCount() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (mesh.hasNormals()) h << "property float nx\nproperty float ny\nproperty float nz\n";
  h << "element face " << mesh.triangleCount() << "\nproperty list uchar uint vertex_indices\nend_header\n";
  std::string out = h.str();
  out.reserve(out.size() + mesh.vertexCount() * (mesh.hasNormals() ? 24 : 12) + mesh.triangleCount() * 13);
  for (size_t v = 0; v < mesh.vertexCount(); ++v) {
    put(out, &mesh.positionsMm[v], 12);
    if (mesh.hasNormals()) put(out, &mesh.normals[v], 12);
  }
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const uint8_t three = 3;
    put(out, &three, 1);
    put(out, &mesh.indices[3 * t], 12);
  }
  return out;
}

std::string stlBytes(const Mesh& mesh) {
  std::string out(80, '\0');
  const char title[] = "angiofuse mesh, world (patient RAS) millimetres";
  std::memcpy(out.data(), title, sizeof(title) - 1);
  const uint32_t count = uint32_t(mesh.triangleCount());
  put(out, &count, 4);
  out.reserve(out.size() + size_t(count) * 50);
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const glm::vec3 a = mesh.positionsMm[mesh.indices[3 * t]], b = mesh.positionsMm[mesh.indices[3 * t + 1]],
                    c = mesh.positionsMm[mesh.indices[3 * t + 2]];
    glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f);
    put(out, &n, 12);
    put(out, &a, 12);
    put(out, &b, 12);
    put(out, &c, 12);
    const uint16_t attribute = 0;
    put(out, &attribute, 2);
  }
  return out;
}

std::string objBytes(const Mesh& mesh) {
  std::string out = "# angiofuse mesh, world (patient RAS) millimetres\n";
  out.reserve(mesh.vertexCount() * 64 + mesh.triangleCount() * 40);
  char line[160];
  for (const glm::vec3& p : mesh.positionsMm) {
    std::snprintf(line, sizeof(line), "v %.9g %.9g %.9g\n", double(p.x), double(p.y), double(p.z));
    out += line;
  }
  for (const glm::vec3& n : mesh.normals) {
    std::snprintf(line, sizeof(line), "vn %.7g %.7g %.7g\n", double(n.x), double(n.y), double(n.z));
    out += line;
  }
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const uint32_t a = mesh.indices[3 * t] + 1, b = mesh.indices[3 * t + 1] + 1, c = mesh.indices[3 * t + 2] + 1;
    if (mesh.hasNormals()) std::snprintf(line, sizeof(line), "f %u//%u %u//%u %u//%u\n", a, a, b, b, c, c);
    else std::snprintf(line, sizeof(line), "f %u %u %u\n", a, b, c);
    out += line;
  }
  return out;
}

}  // namespace

Result<MeshFormat> meshFormatFromPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".stl") return MeshFormat::Stl;
  if (ext == ".obj") return MeshFormat::Obj;
  return makeError(ErrorCode::InvalidArgument, "'" + path + "': unknown mesh extension '" + ext + "' (expected .ply, .stl or .obj)");
}

Status writeMesh(const Mesh& mesh, const std::string& path) {
  AF_ASSIGN(const MeshFormat format, meshFormatFromPath(path));
  return writeMesh(mesh, path, format);
}

Status writeMesh(const Mesh& mesh, const std::string& path, MeshFormat format) {
  if (Status s = validateMesh(mesh, "'" + path + "'"); !s.ok()) return s;
  switch (format) {
    case MeshFormat::Ply: return writeFileAtomically(path, plyBytes(mesh));
    case MeshFormat::Stl:
      if (mesh.triangleCount() > 0xFFFFFFFFull)
        return makeError(ErrorCode::Unsupported, "'" + path + "': too many triangles for STL");
      return writeFileAtomically(path, stlBytes(mesh));
    case MeshFormat::Obj: return writeFileAtomically(path, objBytes(mesh));
  }
  return makeError(ErrorCode::InvalidArgument, "'" + path + "': unknown mesh format");
}

}  // namespace af::io

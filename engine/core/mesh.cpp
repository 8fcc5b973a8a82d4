#include "core/mesh.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace af {

Status validateMesh(const Mesh& mesh, const std::string& what) {
  if (mesh.indices.size() % 3 != 0)
    return makeError(ErrorCode::InvalidArgument,
                     what + ": index count " + std::to_string(mesh.indices.size()) + " is not a multiple of 3");
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positionsMm.size())
    return makeError(ErrorCode::InvalidArgument, what + ": " + std::to_string(mesh.normals.size()) +
                                                     " normals for " + std::to_string(mesh.positionsMm.size()) +
                                                     " vertices");
  const size_t n = mesh.positionsMm.size();
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= n)
      return makeError(ErrorCode::InvalidArgument, what + ": index " + std::to_string(mesh.indices[i]) +
                                                       " at " + std::to_string(i) + " is out of range (" +
                                                       std::to_string(n) + " vertices)");
  auto finite = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  auto text = [](const glm::vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
    return std::string(buf);
  };
  for (size_t i = 0; i < n; ++i)
    if (!finite(mesh.positionsMm[i]))
      return makeError(ErrorCode::NumericalFailure, what + ": the position of vertex " + std::to_string(i) + " " +
                                                        text(mesh.positionsMm[i]) + " is not finite");
  // A NaN normal renders as black or garbage shading; it is as wrong as a NaN position.
  for (size_t i = 0; i < mesh.normals.size(); ++i)
    if (!finite(mesh.normals[i]))
      return makeError(ErrorCode::NumericalFailure, what + ": the normal of vertex " + std::to_string(i) + " " +
                                                        text(mesh.normals[i]) + " is not finite");
  return {};
}

namespace {
template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
}  // namespace

bool identicalMeshes(const Mesh& a, const Mesh& b) {
  return sameBytes(a.positionsMm, b.positionsMm) && sameBytes(a.normals, b.normals) &&
         sameBytes(a.indices, b.indices);
}

void computeVertexNormals(Mesh& mesh) {
  std::vector<Vec3> sum(mesh.positionsMm.size(), Vec3(0.0));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const Vec3 pa(mesh.positionsMm[a]), pb(mesh.positionsMm[b]), pc(mesh.positionsMm[c]);
    const Vec3 n = glm::cross(pb - pa, pc - pa);  // length = 2 * area: area weighting
    sum[a] += n;
    sum[b] += n;
    sum[c] += n;
  }
  mesh.normals.resize(mesh.positionsMm.size());
  for (size_t i = 0; i < sum.size(); ++i) {
    const double len = glm::length(sum[i]);
    mesh.normals[i] = len > 0.0 ? glm::vec3(sum[i] / len) : glm::vec3(0.0f);
  }
}

Mesh transformMesh(const Mesh& mesh, const Mat4& bFromA) {
  Mesh out;
  out.positionsMm.resize(mesh.positionsMm.size());
  for (size_t i = 0; i < mesh.positionsMm.size(); ++i)
    out.positionsMm[i] = glm::vec3(transformPoint(bFromA, Vec3(mesh.positionsMm[i])));
  const Mat3 linear(bFromA);
  const Mat3 normalFrom = glm::transpose(glm::inverse(linear));
  out.normals.resize(mesh.normals.size());
  for (size_t i = 0; i < mesh.normals.size(); ++i) {
    const Vec3 n = normalFrom * Vec3(mesh.normals[i]);
    const double len = glm::length(n);
    out.normals[i] = len > 0.0 ? glm::vec3(n / len) : glm::vec3(0.0f);
  }
  out.indices = mesh.indices;
  if (glm::determinant(linear) < 0.0)
    for (size_t t = 0; t + 2 < out.indices.size(); t += 3) std::swap(out.indices[t + 1], out.indices[t + 2]);
  return out;
}

void flipOrientation(Mesh& mesh) {
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
  for (glm::vec3& n : mesh.normals) n = -n;
}

bool meshBounds(const Mesh& mesh, Vec3& minMm, Vec3& maxMm) {
  if (mesh.positionsMm.empty()) return false;
  minMm = maxMm = Vec3(mesh.positionsMm[0]);
  for (const glm::vec3& p : mesh.positionsMm) {
    minMm = glm::min(minMm, Vec3(p));
    maxMm = glm::max(maxMm, Vec3(p));
  }
  return true;
}

}  // namespace af

// Mesh: an indexed triangle mesh in world coordinates (patient RAS mm), as the segmentation
// produces it and the renderer draws it. Float positions and normals because the data goes to
// the GPU; measures (area, volume) are accumulated in double (core/mesh_topology.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/math.h"
#include "core/result.h"

namespace af {

struct Mesh {
  std::vector<glm::vec3> positionsMm;  // world (patient RAS) millimetres
  std::vector<glm::vec3> normals;      // unit outward normals, one per vertex, or empty
  std::vector<uint32_t> indices;       // 3 per triangle, counter-clockwise seen from outside

  size_t vertexCount() const { return positionsMm.size(); }
  size_t triangleCount() const { return indices.size() / 3; }
  bool empty() const { return indices.empty(); }
  bool hasNormals() const { return !normals.empty(); }
};

// Checks the invariants: indices a multiple of 3 and in range, normals empty or one per vertex,
// all positions finite. `what` names the mesh in the message.
Status validateMesh(const Mesh& mesh, const std::string& what);

// Bit-exact equality of positions, normals and indices (the determinism tests rely on it).
bool identicalMeshes(const Mesh& a, const Mesh& b);

// Area-weighted vertex normals from the triangles (outward for a consistently oriented mesh).
void computeVertexNormals(Mesh& mesh);

// Applies bFromA to positions (and its inverse transpose to normals). A mirroring transform
// (negative determinant) also reverses every triangle so that the winding stays outward.
Mesh transformMesh(const Mesh& mesh, const Mat4& bFromA);

// Reverses the winding of every triangle and negates the normals.
void flipOrientation(Mesh& mesh);

// Axis-aligned bounds of the positions; false for a mesh without vertices.
bool meshBounds(const Mesh& mesh, Vec3& minMm, Vec3& maxMm);

}  // namespace af

// Mesh files: PLY (binary little endian, with normals when present), STL (binary) and OBJ
// (text, 1-based, with vn when normals are present). Positions are world (patient RAS) mm as in
// the Mesh; STL and OBJ have no unit field, so viewers read millimetres. Writes go to a temporary
// file in the same folder that is renamed into place, so a failed write never leaves a partial
// file that looks valid. Every message names the path.
#pragma once

#include <string>

#include "core/mesh.h"
#include "core/result.h"

namespace af::io {

enum class MeshFormat { Ply, Stl, Obj };

// From the extension (.ply, .stl, .obj, case-insensitive); anything else is an error.
Result<MeshFormat> meshFormatFromPath(const std::string& path);

Status writeMesh(const Mesh& mesh, const std::string& path);  // format by extension
Status writeMesh(const Mesh& mesh, const std::string& path, MeshFormat format);

// Reads binary little-endian PLY (ply_reader.cpp): vertex properties x y z [nx ny nz], each
// float or double, in any order and placed by name; an optional face element after the vertices
// with one `list uchar int|uint vertex_indices` property of triangles. Everything else (other
// elements, properties or formats, non-finite positions or normals, bytes after the last face)
// is an InvalidFile error naming the path and the header line or value.
Result<Mesh> readPly(const std::string& path);

}  // namespace af::io

// Raw voxel files described by a small JSON sidecar.
//
// A volume X is stored as X.raw (the voxels, x fastest, then y, then z, no padding) plus X.json:
//   {
//     "file": "X.raw",                  required; relative to the sidecar's folder, or absolute
//     "dims": [nx, ny, nz],             required; integers in 1..65535
//     "voxel_type": "uint16",           required; uint8 | int16 | uint16 | float32
//     "spacing_mm": [sx, sy, sz],       finite and > 0; required unless world_from_voxel is given
//     "origin_mm": [ox, oy, oz],        optional with spacing_mm: world (RAS mm) of voxel (0,0,0)
//     "world_from_voxel": [[r0],[r1],[r2],[r3]],  row-major 4x4 (RAS mm), instead of spacing/origin
//     "byte_order": "little",           optional; "little" (default) or "big"
//     "rescale_slope": 1.0,             optional; physical = slope * stored + intercept
//     "rescale_intercept": 0.0,         optional
//     "header_bytes": 0,                optional; bytes to skip at the start of the raw file
//     "description": "..."              optional free text
//   }
// The raw file must be exactly header_bytes + nx*ny*nz*voxel bytes long: a mismatch almost
// always means wrong dims or type, so it is an error rather than a silent crop. Unknown keys
// are errors too, so that a typo ("spacing") cannot silently fall back to a default.
// Raw files are never decompressed (random voxels may start with the gzip magic).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/volume.h"

namespace af::io {

struct RawSidecar {
  std::string dataPath;  // resolved against the sidecar's folder
  Dims3 dims;
  VoxelType type = VoxelType::UInt8;
  Mat4 worldFromVoxel = Mat4(1.0);
  bool bigEndian = false;
  double rescaleSlope = 1.0, rescaleIntercept = 0.0;
  uint64_t headerBytes = 0;
};

// Validates every field; `sidecarPath` names the source in messages and anchors "file".
Result<RawSidecar> parseRawSidecar(const nlohmann::json& sidecar, const std::string& sidecarPath);
// The sidecar path for X.json or X.raw (X.json beside it).
std::string rawSidecarPathFor(const std::string& path);
// Reads X.json, or X.raw with X.json beside it.
Result<Volume> readRawVolume(const std::string& path);
// Writes X.raw (host little-endian order recorded in the sidecar) and then X.json, each
// atomically; `path` may name either file.
Status writeRawVolume(const Volume& volume, const std::string& path);

}  // namespace af::io

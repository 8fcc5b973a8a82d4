// Transform files: {"moving_from_fixed": [[r0], [r1], [r2], [r3]]} (row-major 4x4, mm), the
// format `angiofuse register` writes and `phantom` / `register --init` read (DESIGN.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/math.h"
#include "core/result.h"

namespace af::io {

// Parses a 4x4 row-major matrix from JSON; `what` names it in messages. Requires finite
// entries and an affine last row (0 0 0 1).
Result<Mat4> matrixFromJson(const nlohmann::json& value, const std::string& what);
// A rigid transform's rotation part is orthonormal with determinant +1, to this tolerance.
constexpr double kRigidTolerance = 1e-6;
// InvalidFile naming `what` when m is not rigid (mirror, scale, shear or singular): the check of
// transform files and of inline matrices (a scene's moving_from_fixed) alike.
Status checkRigid(const Mat4& m, const std::string& what);
// Reads the "moving_from_fixed" matrix of a transform file and checks it is rigid when
// requireRigid is set.
Result<Mat4> readTransformFile(const std::string& path, bool requireRigid = true);
// The "verdict" a registration stamped into a transform file ("confirmed" or the reason it is
// not, registration/verdict.h); "" when the file has none (hand-written, or written before the
// verdict existed). Read after readTransformFile accepted the file.
std::string transformFileVerdict(const std::string& path);
Status writeTransformFile(const Mat4& movingFromFixed, const std::string& path,
                          const nlohmann::json& extra = nlohmann::json::object());

}  // namespace af::io

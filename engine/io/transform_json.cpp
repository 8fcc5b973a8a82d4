#include "io/transform_json.h"
#include "core/read_faults.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/file_util.h"
#include "io/output_file.h"

namespace af::io {

Result<Mat4> matrixFromJson(const nlohmann::json& value, const std::string& what) {
  if (!value.is_array() || value.size() != 4)
    return makeError(ErrorCode::InvalidFile, what + " must be an array of 4 rows");
  RowMajor4 rows{};
  for (size_t r = 0; r < 4; ++r) {
    if (!value[r].is_array() || value[r].size() != 4)
      return makeError(ErrorCode::InvalidFile, what + ": row " + std::to_string(r) + " must hold 4 numbers");
    for (size_t c = 0; c < 4; ++c) {
      if (!value[r][c].is_number())
        return makeError(ErrorCode::InvalidFile, what + ": entry [" + std::to_string(r) + "][" + std::to_string(c) +
                                                     "] is not a number");
      rows[r][c] = value[r][c].get<double>();
      if (!std::isfinite(rows[r][c]))
        return makeError(ErrorCode::InvalidFile, what + ": entry [" + std::to_string(r) + "][" + std::to_string(c) +
                                                     "] is not finite");
    }
  }
  if (rows[3][0] != 0.0 || rows[3][1] != 0.0 || rows[3][2] != 0.0 || rows[3][3] != 1.0)
    return makeError(ErrorCode::InvalidFile, what + ": last row must be [0, 0, 0, 1]");
  return fromRowMajor(rows);
}

Result<Mat4> readTransformFile(const std::string& path, bool requireRigid) {
  AF_TRY(checkInputFile(path, "transform file"));
  AF_TRY(checkInjectedReadFault(path));
  std::ifstream in(path);
  if (!in) return makeError(ErrorCode::IoError, "cannot open transform file '" + path + "'");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return makeError(ErrorCode::InvalidFile, "transform file '" + path + "' is not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("moving_from_fixed"))
    return makeError(ErrorCode::InvalidFile, "transform file '" + path + "' has no \"moving_from_fixed\" matrix");
  auto m = matrixFromJson(doc["moving_from_fixed"], "'" + path + "' moving_from_fixed");
  if (!m.ok()) return m.error();
  if (requireRigid) AF_TRY(checkRigid(*m, "transform file '" + path + "': moving_from_fixed"));
  return m;
}

Status checkRigid(const Mat4& m, const std::string& what) {
  const double det = glm::determinant(Mat3(m));
  const double offOrthonormal = orthonormalityError(m);
  if (offOrthonormal > kRigidTolerance || std::abs(det - 1.0) > kRigidTolerance) {
    const char* kind = det < 0.0 ? "a mirror" : std::abs(det) < kRigidTolerance ? "singular" : "not a rotation";
    return makeError(ErrorCode::InvalidFile,
                     what + " is not a rigid transform: its rotation part is " + kind + " (determinant " +
                         formatNumber(det) + ", deviation from orthonormal " + formatNumber(offOrthonormal) +
                         "; a rigid transform has an orthonormal rotation with determinant +1, to 1e-6)");
  }
  return {};
}

std::string transformFileVerdict(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "";
  try {
    const nlohmann::json doc = nlohmann::json::parse(in);
    if (doc.is_object() && doc.contains("verdict") && doc["verdict"].is_string()) return doc["verdict"].get<std::string>();
  } catch (const nlohmann::json::exception&) {
  }
  return "";
}

Status writeTransformFile(const Mat4& movingFromFixed, const std::string& path, const nlohmann::json& extra) {
  nlohmann::json doc = extra.is_object() ? extra : nlohmann::json::object();
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : toRowMajor(movingFromFixed)) rows.push_back({row[0], row[1], row[2], row[3]});
  doc["moving_from_fixed"] = rows;
  return writeFileAtomically(path, doc.dump(2) + "\n");
}

}  // namespace af::io

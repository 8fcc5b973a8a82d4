// Small strict readers shared by the geometry JSON formats (pose, calibration): every getter
// names the key and the problem, and rejects non-finite numbers, so that a malformed file never
// yields a silently defaulted value.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "core/math.h"
#include "core/result.h"

namespace af::geometry::json_util {

inline Error fileError(const std::string& message) {
  return makeError(ErrorCode::InvalidFile, message);
}
// A check's refusal as a file error, for a reader checking a key's value where it parses it:
// AF_TRY(asFileError(checkRange(value, range, what + ".key"))).
inline Status asFileError(const Status& s) { return s.ok() ? s : Status(fileError(s.error().message)); }

// Rejects keys of `object` outside `allowed` (a typo must not fall back to a default).
Status checkKeys(const nlohmann::json& object, std::initializer_list<const char*> allowed,
                 const std::string& what);
Result<double> getNumber(const nlohmann::json& object, const char* key, const std::string& what);
Result<int> getInt(const nlohmann::json& value, const std::string& what);
// Fixed-length array of finite numbers.
Status getNumbers(const nlohmann::json& object, const char* key, double* out, int n,
                  const std::string& what);
Result<Vec3> getVec3(const nlohmann::json& object, const char* key, const std::string& what);
// A file name: a non-empty string without NUL characters (io::checkFileNameText).
Result<std::string> getFileName(const nlohmann::json& object, const char* key, const std::string& what);

Result<std::string> readTextFile(const std::string& path);
// Atomically, under the output rule of io/output_file.h (pose and calibration files).
Status writeTextFile(const std::string& path, const std::string& text);
Result<nlohmann::json> parseJson(const std::string& text);

}  // namespace af::geometry::json_util

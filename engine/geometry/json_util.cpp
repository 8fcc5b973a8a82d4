#include "geometry/json_util.h"
#include "core/read_faults.h"
#include "io/file_util.h"
#include "io/output_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace af::geometry::json_util {

Status checkKeys(const nlohmann::json& object, std::initializer_list<const char*> allowed,
                 const std::string& what) {
  for (const auto& item : object.items()) {
    bool known = false;
    for (const char* key : allowed) known = known || item.key() == key;
    if (!known) {
      std::string list;
      for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
      return fileError(what + ": unknown key '" + item.key() + "' (expected " + list + ")");
    }
  }
  return {};
}

namespace {
Result<double> asNumber(const nlohmann::json& v, const std::string& what) {
  if (!v.is_number()) return fileError(what + " must be a number, got " + std::string(v.type_name()));
  const double d = v.get<double>();
  if (!std::isfinite(d)) return fileError(what + " must be finite");
  return d;
}
}  // namespace

Result<double> getNumber(const nlohmann::json& object, const char* key, const std::string& what) {
  const auto it = object.find(key);
  if (it == object.end()) return fileError(what + ": missing '" + key + "'");
  return asNumber(*it, what + ": '" + key + "'");
}

Result<int> getInt(const nlohmann::json& v, const std::string& what) {
  if (!v.is_number_integer()) return fileError(what + " must be an integer");
  const auto i = v.get<long long>();
  if (i < -2147483647LL || i > 2147483647LL) return fileError(what + " is out of range");
  return static_cast<int>(i);
}

Status getNumbers(const nlohmann::json& object, const char* key, double* out, int n,
                  const std::string& what) {
  const auto it = object.find(key);
  if (it == object.end()) return fileError(what + ": missing '" + key + "'");
  if (!it->is_array() || static_cast<int>(it->size()) != n)
    return fileError(what + ": '" + key + "' must be an array of " + std::to_string(n) + " numbers");
  for (int k = 0; k < n; ++k) {
    AF_ASSIGN(out[k], asNumber((*it)[k], what + ": '" + key + "'[" + std::to_string(k) + "]"));
  }
  return {};
}

Result<Vec3> getVec3(const nlohmann::json& object, const char* key, const std::string& what) {
  double v[3];
  AF_TRY(getNumbers(object, key, v, 3, what));
  return Vec3(v[0], v[1], v[2]);
}

Result<std::string> getFileName(const nlohmann::json& object, const char* key, const std::string& what) {
  const auto it = object.find(key);
  if (it == object.end()) return fileError(what + ": missing '" + key + "'");
  if (!it->is_string() || it->get<std::string>().empty())
    return fileError(what + ": '" + key + "' must be a non-empty file name");
  std::string name = it->get<std::string>();
  AF_TRY(io::checkFileNameText(name, what + ": '" + key + "'"));
  return name;
}

Result<std::string> readTextFile(const std::string& path) {
  AF_TRY(io::checkInputFile(path));  // a FIFO would block the open; a folder is not "missing"
  AF_TRY(checkInjectedReadFault(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::IoError, "cannot open '" + path + "' for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return makeError(ErrorCode::IoError, "error reading '" + path + "'");
  return s.str();
}

Status writeTextFile(const std::string& path, const std::string& text) {
  return io::writeFileAtomically(path, text);
}

Result<nlohmann::json> parseJson(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    return fileError(std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace af::geometry::json_util

// Helpers shared by the subcommands for their JSON results.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/math.h"

namespace af::app {

nlohmann::json matrixJson(const Mat4& m);  // row-major nested arrays
nlohmann::json vecJson(const Vec3& v);
// Prints the command's result as the last line on stdout.
void printResult(const nlohmann::json& result);
// Writes a JSON document atomically (temporary file, then rename).
void writeJsonFile(const nlohmann::json& doc, const std::string& path);
// Creates a folder (and parents) for outputs or throws CommandError naming it.
void ensureDirectory(const std::string& path);

}  // namespace af::app

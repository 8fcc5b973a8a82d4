// Helpers shared by the subcommands for their JSON results.
#pragma once

#include <nlohmann/json.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace af::app {

nlohmann::json matrixJson(const Mat4& m);  // row-major nested arrays
nlohmann::json vecJson(const Vec3& v);
// Prints the command's result as the last line on stdout.
void printResult(const nlohmann::json& result);
// Writes a JSON document atomically (temporary file, then rename).
void writeJsonFile(const nlohmann::json& doc, const std::string& path);
// Refuses an output path the writers would refuse (io/output_file.h: a device, FIFO, folder or
// socket) before a command's long work, naming the option; empty `path` (not given) passes.
void checkOutputOption(const std::string& command, const std::string& option, const std::string& path);
// Creates a folder (and parents) for outputs or throws CommandError naming it.
void ensureDirectory(const std::string& path);
// The fused frame's three stencil regions as 8-bit masks (255 inside) in dir:
// region_background.png, region_vessel.png, region_slab.png.
void writeRegionMasks(const std::vector<uint8_t>& stencil, int width, int height, const std::string& dir);

}  // namespace af::app

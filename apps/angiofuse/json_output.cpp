#include "apps/angiofuse/json_output.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apps/angiofuse/commands.h"
#include "io/image_io.h"
#include "io/output_file.h"

namespace af::app {

nlohmann::json matrixJson(const Mat4& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : toRowMajor(m)) rows.push_back({row[0], row[1], row[2], row[3]});
  return rows;
}

nlohmann::json vecJson(const Vec3& v) { return {v.x, v.y, v.z}; }

void printResult(const nlohmann::json& result) {
  std::fflush(stderr);
  std::printf("%s\n", result.dump(2).c_str());
  std::fflush(stdout);
}

void writeJsonFile(const nlohmann::json& doc, const std::string& path) {
  check(io::writeFileAtomically(path, doc.dump(2) + "\n"));
}

void checkOutputOption(const std::string& command, const std::string& option, const std::string& path) {
  if (path.empty()) return;
  const Status s = io::checkOutputPath(path);
  if (!s.ok()) throw CommandError(command + ": " + option + ": " + s.error().message);
}

void ensureDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (!std::filesystem::is_directory(path, ec))
    throw CommandError("cannot create output folder '" + path + "'");
}

void writeRegionMasks(const std::vector<uint8_t>& stencil, int width, int height, const std::string& dir) {
  ensureDirectory(dir);
  const char* names[3] = {"region_background.png", "region_vessel.png", "region_slab.png"};
  for (int r = 0; r < 3; ++r) {
    Image mask(width, height);
    for (size_t i = 0; i < stencil.size(); ++i) mask.pixels[i] = stencil[i] == r ? 1.0f : 0.0f;
    check(io::writePng(mask, (std::filesystem::path(dir) / names[r]).string(), {0.0, 1.0}));
  }
}

}  // namespace af::app

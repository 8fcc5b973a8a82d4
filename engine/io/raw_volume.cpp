#include "io/raw_volume.h"
#include "core/read_faults.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "io/file_util.h"

namespace af::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A sidecar is a few hundred bytes; anything this large is not one, and is not read into memory.
constexpr uint64_t kMaxSidecarBytes = uint64_t(1) << 20;

Error fieldError(const std::string& sidecarPath, const std::string& field, const std::string& problem) {
  return makeError(ErrorCode::InvalidFile, "'" + sidecarPath + "': field \"" + field + "\" " + problem);
}

std::string typeOf(const json& v) { return v.type_name(); }

Result<double> finiteNumber(const json& v, const std::string& sidecarPath, const std::string& field) {
  if (!v.is_number()) return fieldError(sidecarPath, field, "must be a number, not " + typeOf(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) return fieldError(sidecarPath, field, "must be finite");
  return d;
}

Result<Vec3> vec3Field(const json& j, const std::string& sidecarPath, const std::string& field) {
  const json& v = j.at(field);
  if (!v.is_array() || v.size() != 3)
    return fieldError(sidecarPath, field, "must be an array of 3 numbers, not " +
                                              (v.is_array() ? std::to_string(v.size()) + " elements" : typeOf(v)));
  Vec3 out(0.0);
  for (int a = 0; a < 3; ++a) {
    AF_ASSIGN(out[a], finiteNumber(v[size_t(a)], sidecarPath, field + "[" + std::to_string(a) + "]"));
  }
  return out;
}

Result<Mat4> matrixField(const json& v, const std::string& sidecarPath) {
  const std::string field = "world_from_voxel";
  if (!v.is_array() || v.size() != 4) return fieldError(sidecarPath, field, "must be 4 rows of 4 numbers (row-major)");
  RowMajor4 rows{};
  for (size_t r = 0; r < 4; ++r) {
    if (!v[r].is_array() || v[r].size() != 4)
      return fieldError(sidecarPath, field, "row " + std::to_string(r) + " must be an array of 4 numbers");
    for (size_t c = 0; c < 4; ++c) {
      AF_ASSIGN(rows[r][c], finiteNumber(v[r][c], sidecarPath, field + "[" + std::to_string(r) + "][" + std::to_string(c) + "]"));
    }
  }
  const Mat4 m = fromRowMajor(rows);
  AF_TRY(validateWorldFromVoxel(m, "'" + sidecarPath + "': field \"world_from_voxel\""));
  return m;
}

Result<json> loadJsonFile(const std::string& path) {
  AF_TRY(checkInputFile(path, "sidecar"));
  AF_ASSIGN(const uint64_t size, fileSizeBytes(path));
  if (size > kMaxSidecarBytes)
    return makeError(ErrorCode::InvalidFile, "'" + path + "': " + std::to_string(size) + " bytes is too large for a JSON sidecar");
  AF_TRY(checkInjectedReadFault(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::IoError, "cannot open '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::exception& e) {
    return makeError(ErrorCode::InvalidFile, "'" + path + "': not valid JSON: " + e.what());
  }
}

}  // namespace

Result<RawSidecar> parseRawSidecar(const json& j, const std::string& sidecarPath) {
  if (!j.is_object()) return makeError(ErrorCode::InvalidFile, "'" + sidecarPath + "': sidecar must be a JSON object");
  static const std::set<std::string> kKnown = {"file", "dims", "voxel_type", "spacing_mm", "origin_mm",
                                               "world_from_voxel", "byte_order", "rescale_slope",
                                               "rescale_intercept", "header_bytes", "description"};
  for (const auto& item : j.items())
    if (!kKnown.count(item.key())) return fieldError(sidecarPath, item.key(), "is not a known sidecar field");
  for (const char* required : {"file", "dims", "voxel_type"})
    if (!j.contains(required)) return fieldError(sidecarPath, required, "is missing");

  RawSidecar s;
  const json& file = j.at("file");
  if (!file.is_string() || file.get<std::string>().empty())
    return fieldError(sidecarPath, "file", "must be a non-empty string");
  AF_TRY(checkFileNameText(file.get<std::string>(), "'" + sidecarPath + "' field \"file\""));
  const fs::path dataPath(file.get<std::string>());
  s.dataPath = dataPath.is_absolute() ? dataPath.string() : (fs::path(sidecarPath).parent_path() / dataPath).string();

  const json& dims = j.at("dims");
  if (!dims.is_array() || dims.size() != 3) return fieldError(sidecarPath, "dims", "must be an array of 3 integers");
  int64_t d[3];
  for (size_t a = 0; a < 3; ++a) {
    if (!dims[a].is_number_integer())
      return fieldError(sidecarPath, "dims[" + std::to_string(a) + "]", "must be an integer, not " + typeOf(dims[a]));
    // Unsigned values above int64 would wrap, and above 2^53 lose digits as a double: the range is
    // checked on the integer, the message quotes the file's text.
    const bool inside = dims[a].is_number_unsigned() ? dims[a].get<uint64_t>() <= uint64_t(kMaxVolumeAxis) &&
                                                           dims[a].get<uint64_t>() >= 1
                                                     : inRange(double(dims[a].get<int64_t>()), kVolumeAxisVoxelsRange);
    if (!inside)
      return makeError(ErrorCode::InvalidFile, "'" + sidecarPath + "': dims[" + std::to_string(a) + "]: " +
                                                   outOfRangeProblem(dims[a].dump(), kVolumeAxisVoxelsRange));
    d[a] = dims[a].get<int64_t>();
  }
  s.dims = Dims3{d[0], d[1], d[2]};
  AF_TRY(validateDims(s.dims, "'" + sidecarPath + "': field \"dims\""));

  const json& type = j.at("voxel_type");
  if (!type.is_string()) return fieldError(sidecarPath, "voxel_type", "must be a string, not " + typeOf(type));
  {
    auto t = voxelTypeFromName(type.get<std::string>());
    if (!t.ok()) return t.error().withContext("'" + sidecarPath + "': field \"voxel_type\"");
    s.type = t.value();
  }

  const bool hasMatrix = j.contains("world_from_voxel");
  if (hasMatrix && (j.contains("spacing_mm") || j.contains("origin_mm")))
    return fieldError(sidecarPath, "world_from_voxel", "cannot be combined with spacing_mm/origin_mm (give one or the other)");
  if (hasMatrix) {
    AF_ASSIGN(s.worldFromVoxel, matrixField(j.at("world_from_voxel"), sidecarPath));
  } else {
    if (!j.contains("spacing_mm")) return fieldError(sidecarPath, "spacing_mm", "is missing (or give world_from_voxel)");
    AF_ASSIGN(const Vec3 spacing, vec3Field(j, sidecarPath, "spacing_mm"));
    const double perAxis[3] = {spacing.x, spacing.y, spacing.z};
    AF_TRY(checkEachInRange(perAxis, 3, kVoxelSpacingMmRange, "'" + sidecarPath + "': spacing_mm", ErrorCode::InvalidFile));
    Vec3 origin(0.0);
    if (j.contains("origin_mm")) {
      AF_ASSIGN(origin, vec3Field(j, sidecarPath, "origin_mm"));
    }
    s.worldFromVoxel = Volume::axisAlignedWorldFromVoxel(spacing, origin);
    AF_TRY(validateWorldFromVoxel(s.worldFromVoxel, "'" + sidecarPath + "': field \"spacing_mm\""));
  }

  if (j.contains("byte_order")) {
    const json& bo = j.at("byte_order");
    if (!bo.is_string() || (bo != "little" && bo != "big"))
      return fieldError(sidecarPath, "byte_order", "must be \"little\" or \"big\", not " + bo.dump());
    s.bigEndian = bo == "big";
  }
  if (j.contains("rescale_slope")) {
    AF_ASSIGN(s.rescaleSlope, finiteNumber(j.at("rescale_slope"), sidecarPath, "rescale_slope"));
    if (s.rescaleSlope == 0.0) return fieldError(sidecarPath, "rescale_slope", "must not be 0");
  }
  if (j.contains("rescale_intercept")) {
    AF_ASSIGN(s.rescaleIntercept, finiteNumber(j.at("rescale_intercept"), sidecarPath, "rescale_intercept"));
  }
  if (j.contains("header_bytes")) {
    const json& hb = j.at("header_bytes");
    if (!hb.is_number_integer() || (!hb.is_number_unsigned() && hb.get<int64_t>() < 0))
      return fieldError(sidecarPath, "header_bytes", "must be a non-negative integer, not " + hb.dump());
    s.headerBytes = hb.get<uint64_t>();
  }
  if (j.contains("description") && !j.at("description").is_string())
    return fieldError(sidecarPath, "description", "must be a string");
  return s;
}

std::string rawSidecarPathFor(const std::string& path) {
  if (hasSuffix(path, ".json")) return path;
  fs::path p(path);
  p.replace_extension(".json");
  return p.string();
}

Result<Volume> readRawVolume(const std::string& path) {
  const std::string sidecarPath = rawSidecarPathFor(path);
  if (Status in = checkInputFile(sidecarPath, "sidecar"); !in.ok()) {
    if (sidecarPath != path && !std::filesystem::exists(sidecarPath))
      return makeError(ErrorCode::IoError, "'" + path + "': raw voxels need a JSON sidecar '" + sidecarPath + "', which does not exist");
    return in.error();
  }
  AF_ASSIGN(const json j, loadJsonFile(sidecarPath));
  AF_ASSIGN(const RawSidecar s, parseRawSidecar(j, sidecarPath));

  const uint64_t dataBytes = uint64_t(s.dims.count()) * voxelTypeSize(s.type);
  if (Status in = checkInputFile(s.dataPath, "raw file"); !in.ok()) return in.error().withContext("'" + sidecarPath + "'");
  AF_ASSIGN(const uint64_t fileBytes, fileSizeBytes(s.dataPath));
  // Checked before allocating anything: the sidecar's dims are only a claim.
  if (fileBytes != s.headerBytes + dataBytes)
    return makeError(ErrorCode::InvalidFile,
                     "'" + sidecarPath + "': raw file '" + s.dataPath + "' has " + std::to_string(fileBytes) +
                         " bytes but header_bytes " + std::to_string(s.headerBytes) + " + dims " +
                         std::to_string(s.dims.x) + " x " + std::to_string(s.dims.y) + " x " + std::to_string(s.dims.z) +
                         " x " + std::to_string(voxelTypeSize(s.type)) + " bytes (" + voxelTypeName(s.type) +
                         ") need " + std::to_string(s.headerBytes + dataBytes));

  auto created = Volume::create(s.dims, s.type, s.worldFromVoxel, s.rescaleSlope, s.rescaleIntercept);
  if (!created.ok()) return created.error().withContext("'" + sidecarPath + "'");
  Volume volume = std::move(created).value();
  AF_TRY(checkInjectedReadFault(s.dataPath));
  std::FILE* f = std::fopen(s.dataPath.c_str(), "rb");
  if (!f) return makeError(ErrorCode::IoError, "cannot open '" + s.dataPath + "'");
  bool ok = std::fseek(f, long(s.headerBytes), SEEK_SET) == 0;
  ok = ok && std::fread(volume.bytes().data(), 1, size_t(dataBytes), f) == size_t(dataBytes);
  std::fclose(f);
  if (!ok) return makeError(ErrorCode::IoError, "'" + s.dataPath + "': read failed (file changed while reading?)");
  if (s.bigEndian == hostIsLittleEndian() && volume.voxelSize() > 1)
    swapBytes(volume.bytes().data(), volume.voxelSize(), size_t(volume.voxelCount()));
  return volume;
}

Status writeRawVolume(const Volume& volume, const std::string& path) {
  const std::string sidecarPath = rawSidecarPathFor(path);
  fs::path rawPath(sidecarPath);
  rawPath.replace_extension(".raw");
  if (!hasSuffix(path, ".json") && !hasSuffix(path, ".raw"))
    return makeError(ErrorCode::InvalidArgument, "cannot write '" + path + "' as raw: the name must end in .raw or .json");
  if (volume.bytes().size() != size_t(volume.voxelCount()) * volume.voxelSize() || volume.voxelCount() == 0)
    return makeError(ErrorCode::InvalidArgument, "cannot write '" + path + "': the volume is empty or inconsistent");

  json j;
  j["file"] = rawPath.filename().string();
  j["dims"] = {volume.dims().x, volume.dims().y, volume.dims().z};
  j["voxel_type"] = voxelTypeName(volume.type());
  const Mat4& m = volume.worldFromVoxel();
  const bool axisAligned = m[0][1] == 0 && m[0][2] == 0 && m[1][0] == 0 && m[1][2] == 0 && m[2][0] == 0 &&
                           m[2][1] == 0 && m[0][0] > 0 && m[1][1] > 0 && m[2][2] > 0;
  if (axisAligned) {
    j["spacing_mm"] = {m[0][0], m[1][1], m[2][2]};
    j["origin_mm"] = {m[3][0], m[3][1], m[3][2]};
  } else {
    const RowMajor4 rows = toRowMajor(m);
    j["world_from_voxel"] = json::array();
    for (const auto& r : rows) j["world_from_voxel"].push_back({r[0], r[1], r[2], r[3]});
  }
  j["byte_order"] = hostIsLittleEndian() ? "little" : "big";
  j["rescale_slope"] = volume.rescaleSlope();
  j["rescale_intercept"] = volume.rescaleIntercept();

  // Voxels first, sidecar last: a reader only trusts a raw file once its sidecar exists.
  AF_ASSIGN(AtomicFile raw, AtomicFile::create(rawPath.string(), 0));
  AF_TRY(raw.write(volume.bytes().data(), volume.bytes().size()));
  AF_TRY(raw.commit());
  const std::string text = j.dump(2) + "\n";
  AF_ASSIGN(AtomicFile side, AtomicFile::create(sidecarPath, 0));
  AF_TRY(side.write(text.data(), text.size()));
  return side.commit();
}

}  // namespace af::io

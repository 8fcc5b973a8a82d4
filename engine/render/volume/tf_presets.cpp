#include "render/volume/tf_presets.h"

#include <cmath>

#include "geometry/json_util.h"
#include "render/volume/tf_presets_data.h"
#include "segmentation/thresholds.h"

namespace af::render {

namespace ju = geometry::json_util;

namespace {

Result<std::vector<GradientOpacityPoint>> gradientPointsFromJson(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array()) return ju::fileError(what + ": \"gradient_opacity\" must be an array");
  std::vector<GradientOpacityPoint> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string where = what + ": gradient_opacity point " + std::to_string(i);
    if (!j[i].is_object()) return ju::fileError(where + " must be an object");
    AF_TRY(ju::checkKeys(j[i], {"gradient_per_mm", "factor"}, where));
    AF_ASSIGN(const double g, ju::getNumber(j[i], "gradient_per_mm", where));
    AF_ASSIGN(const double f, ju::getNumber(j[i], "factor", where));
    out.push_back({g, f});
  }
  return out;
}

Result<PresetDefaults> defaultsFromJson(const nlohmann::json& j, const std::string& what) {
  const std::string where = what + ": defaults";
  if (!j.is_object()) return ju::fileError(where + " must be an object");
  AF_TRY(ju::checkKeys(j, {"classification", "step_mm", "measured"}, where));
  PresetDefaults d;
  if (j.contains("classification")) {
    if (!j["classification"].is_string()) return ju::fileError(where + ".classification must be a string");
    auto c = classificationFromName(j["classification"].get<std::string>());
    if (!c.ok()) return ju::fileError(where + ".classification: " + c.error().message);
    d.classification = *c;
  }
  if (j.contains("step_mm")) {
    AF_ASSIGN(const double step, ju::getNumber(j, "step_mm", where));
    AF_TRY(ju::asFileError(checkRange(step, kRayStepMmRange, where + ".step_mm")));
    d.stepMm = step;
  }
  if (j.contains("measured") && !j["measured"].is_string()) return ju::fileError(where + ".measured must be a string");
  return d;
}

}  // namespace

double placeRelativeValue(double r, const TransferPreset& p) {
  if (p.units == "contrast") return p.backgroundValue + r * (p.vesselValue - p.backgroundValue);
  // Piecewise linear through (0, background), (1/2, wall), (1, vessel), extended beyond 1.
  if (r <= 0.5) return p.backgroundValue + 2.0 * r * (p.wallValue - p.backgroundValue);
  return p.wallValue + 2.0 * (r - 0.5) * (p.vesselValue - p.wallValue);
}

std::vector<std::string> transferPresetNames() {
  std::vector<std::string> names;
  for (const auto& p : kTransferPresetData) names.emplace_back(p.name);
  names.emplace_back("auto");
  return names;
}

Result<TransferPreset> transferPresetFromJson(const nlohmann::json& json, const Volume& volume, const std::string& what) {
  TransferPreset preset;
  preset.name = what;
  preset.units = "physical";
  nlohmann::json points = json;
  if (json.is_object()) {
    AF_TRY(ju::checkKeys(json, {"name", "description", "units", "points", "gradient_opacity", "widgets", "defaults"}, what));
    if (json.contains("defaults")) {
      AF_ASSIGN(preset.defaults, defaultsFromJson(json["defaults"], what));
    }
    if (json.contains("widgets")) {
      AF_ASSIGN(preset.widgets, TransferWidgets::fromJson(json["widgets"], what));
    }
    if (!json.contains("points") && preset.widgets.empty()) return ju::fileError(what + ": needs \"points\" or \"widgets\"");
    // Widgets alone: the 1-D function is transparent over their value range.
    points = json.contains("points") ? json["points"]
                                     : nlohmann::json::array({{{"value", preset.widgets.valueMin()}},
                                                              {{"value", preset.widgets.valueMax()}}});
    if (json.contains("units")) {
      if (!json["units"].is_string()) return ju::fileError(what + ": \"units\" must be a string");
      preset.units = json["units"].get<std::string>();
      if (preset.units != "hu" && preset.units != "physical" && preset.units != "vessel" && preset.units != "contrast")
        return ju::fileError(what + ": units '" + preset.units + "' is not hu, physical, vessel or contrast");
    }
    if (json.contains("gradient_opacity")) {
      AF_ASSIGN(preset.gradientOpacity, gradientPointsFromJson(json["gradient_opacity"], what));
    }
  } else if (!json.is_array()) {
    return ju::fileError(what + ": a transfer function is an array of points or an object with \"points\"");
  }
  auto tf = TransferFunction::fromJson(points);
  if (!tf.ok()) return tf.error().withContext(what);
  if (preset.units == "vessel" || preset.units == "contrast") {
    if (!preset.widgets.empty())
      return ju::fileError(what + ": widgets are in physical units (value and |gradient| per mm): give \"units\": \"hu\" or \"physical\", not '" +
                           preset.units + "'");
    auto thresholds = seg::automaticThresholds(volume);
    if (!thresholds.ok())
      return makeError(ErrorCode::InvalidArgument, what + ": relative (" + preset.units + ") units need the volume's vessel and background modes: " +
                                                       thresholds.error().message);
    preset.backgroundValue = thresholds->backgroundValue;
    preset.wallValue = thresholds->lower;
    preset.vesselValue = thresholds->vesselValue;
    std::vector<TransferPoint> placed = tf->points();
    for (TransferPoint& p : placed) p.value = placeRelativeValue(p.value, preset);
    auto scaled = TransferFunction::create(placed);
    if (!scaled.ok()) return scaled.error().withContext(what + " (placed on the volume's background and vessel modes)");
    preset.transferFunction = std::move(scaled).value();
  } else {
    preset.transferFunction = std::move(tf).value();
  }
  return preset;
}

Result<TransferPreset> loadTransferPreset(const std::string& nameOrPath, const Volume& volume) {
  const std::string name = nameOrPath == "auto" ? "3dra" : nameOrPath;
  for (const auto& p : kTransferPresetData)
    if (name == p.name) {
      auto json = ju::parseJson(p.json);
      if (!json.ok()) return json.error().withContext("preset " + name);
      auto preset = transferPresetFromJson(*json, volume, "preset " + nameOrPath);
      if (preset.ok()) preset->name = nameOrPath;
      return preset;
    }
  if (nameOrPath.find('/') == std::string::npos && nameOrPath.find('.') == std::string::npos) {
    std::string known;
    for (const auto& n : transferPresetNames()) known += (known.empty() ? "" : ", ") + n;
    return makeError(ErrorCode::InvalidArgument, "unknown transfer-function preset '" + nameOrPath + "' (presets: " + known +
                                                     "; or give a TF.json path)");
  }
  AF_ASSIGN(const std::string text, ju::readTextFile(nameOrPath));
  auto json = ju::parseJson(text);
  if (!json.ok()) return json.error().withContext("transfer function '" + nameOrPath + "'");
  return transferPresetFromJson(*json, volume, "transfer function '" + nameOrPath + "'");
}

}  // namespace af::render

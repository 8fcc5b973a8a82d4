#include "render/volume/render_spec.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <tuple>

#include "geometry/json_util.h"
#include "render/volume/tf_presets.h"
#include "segmentation/thresholds.h"

namespace af::render {

namespace ju = geometry::json_util;

Result<ResolvedRender> resolveRenderSpec(const RenderSpec& a, const Volume& volume) {
  ResolvedRender r;
  VolumeRenderSettings& s = r.settings;
  auto field = [](const char* name, const Error& e) { return makeError(e.code, std::string(name) + ": " + e.message); };
  auto mode = compositeModeFromName(a.mode);
  if (!mode.ok()) return field("mode", mode.error());
  s.mode = *mode;
  if (a.method != "raycast" && a.method != "slicing")
    return makeError(ErrorCode::InvalidArgument, "method: unknown method '" + a.method + "' (one of raycast, slicing)");
  s.method = a.method == "slicing" ? RenderMethod::Slicing : RenderMethod::RayCast;
  auto cls = classificationFromName(a.classification.value_or("post"));
  if (!cls.ok()) return field("classification", cls.error());
  s.classification = *cls;
  auto interp = interpolationFromName(a.interpolation);
  if (!interp.ok()) return field("interpolation", interp.error());
  s.interpolation = *interp;
  if (a.gradient != "central" && a.gradient != "sobel")
    return makeError(ErrorCode::InvalidArgument, "gradient: unknown operator '" + a.gradient + "' (one of central, sobel)");
  s.gradient = a.gradient == "sobel" ? GradientOperator::Sobel : GradientOperator::CentralDifference;
  s.stepMm = a.stepMm.value_or(kDefaultStepMm);
  s.earlyTerminationTransmittance = a.earlyTermination;
  s.shading = a.shading;
  s.depthShading = a.depthShading;
  s.emptySpaceSkipping = a.skipping;
  s.adaptiveResultBound = a.skipping && a.adaptiveBound;
  s.adaptive = a.adaptive;
  s.clipPlanes = a.clipPlanes;
  if (s.mode == CompositeMode::Dvr) {
    auto preset = a.inlineTf.is_null() ? loadTransferPreset(a.tf, volume) : transferPresetFromJson(a.inlineTf, volume, "tf");
    if (!preset.ok()) return field("tf", preset.error());
    s.transferFunction = preset->transferFunction;
    s.gradientOpacity = preset->gradientOpacity;
    s.widgets = preset->widgets;
    r.tfName = a.inlineTf.is_null() ? preset->name : "inline";
    const PresetDefaults& d = preset->defaults;
    std::string applied;
    if (!a.stepMm && d.stepMm) {
      s.stepMm = *d.stepMm;
      std::ostringstream text;
      text << "step_mm " << s.stepMm;
      applied = text.str();
    }
    if (!a.classification && d.classification) {
      s.classification = *d.classification;
      applied += std::string(applied.empty() ? "" : ", ") + "classification " + classificationName(s.classification);
    }
    if (!applied.empty()) r.defaultsApplied = "preset " + r.tfName + ": " + applied;
  }
  const ValueRange range = volume.valueRange();
  if (a.window) {
    const auto& w = *a.window;
    if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !(w[0] < w[1]))
      return makeError(ErrorCode::InvalidArgument, "window needs finite low < high");
    s.windowLow = w[0];
    s.windowHigh = w[1];
    r.windowGiven = true;
  } else {
    s.windowLow = range.min;
    s.windowHigh = range.max > range.min ? range.max : range.min + 1.0;
  }
  s.missValue = s.mode == CompositeMode::MinIp ? range.max : range.min;
  const bool needsThreshold =
      (s.mode == CompositeMode::Iso && !a.iso) || (s.mode == CompositeMode::Cvp && !a.cvpThreshold);
  if (needsThreshold) {
    auto t = seg::automaticThresholds(volume);
    if (!t.ok())
      return makeError(ErrorCode::InvalidArgument,
                       std::string(s.mode == CompositeMode::Iso ? "iso" : "cvp_threshold") +
                           ": no automatic vessel threshold for this volume (" + t.error().message + "); give one");
    s.isoValue = s.cvpThreshold = t->lower;
  }
  if (a.iso) s.isoValue = *a.iso;
  s.isoRefineStepMm = a.isoRefineMm;
  if (s.mode == CompositeMode::Iso && !a.stepMm && s.isoRefineStepMm > 0.0) {
    s.stepMm = kDefaultIsoStepMm;
    std::ostringstream text;
    text << "iso with the search between samples: step_mm " << s.stepMm;
    r.defaultsApplied = text.str();
  }
  if (a.cvpThreshold) s.cvpThreshold = *a.cvpThreshold;
  if (!std::isfinite(s.isoValue) || !std::isfinite(s.cvpThreshold))
    return makeError(ErrorCode::InvalidArgument, "iso and cvp_threshold must be finite");
  AF_TRY(validateRenderSettings(s));
  return r;
}

namespace {

Result<std::string> getString(const nlohmann::json& o, const char* key, const std::string& what) {
  if (!o[key].is_string()) return ju::fileError(what + "." + key + " must be a string");
  return o[key].get<std::string>();
}

Result<bool> getBool(const nlohmann::json& o, const char* key, const std::string& what) {
  if (!o[key].is_boolean()) return ju::fileError(what + "." + key + " must be true or false");
  return o[key].get<bool>();
}

}  // namespace

Result<RenderSpec> renderSpecFromJson(const nlohmann::json& j, const std::string& what, const std::string& baseDir) {
  if (!j.is_object()) return ju::fileError(what + " must be an object");
  AF_TRY(ju::checkKeys(j, {"mode", "method", "tf", "classification", "interpolation", "gradient", "step_mm",
                           "early_termination", "shading", "depth_shading", "skipping", "adaptive_bound", "window", "iso",
                           "iso_refine_mm", "cvp_threshold", "adaptive", "clip_planes"},
                       what));
  RenderSpec s;
  if (j.contains("mode")) { AF_ASSIGN(s.mode, getString(j, "mode", what)); }
  if (j.contains("method")) { AF_ASSIGN(s.method, getString(j, "method", what)); }
  if (j.contains("classification")) {
    AF_ASSIGN(std::string c, getString(j, "classification", what));
    s.classification = c;
  }
  if (j.contains("interpolation")) { AF_ASSIGN(s.interpolation, getString(j, "interpolation", what)); }
  if (j.contains("gradient")) { AF_ASSIGN(s.gradient, getString(j, "gradient", what)); }
  if (j.contains("tf")) {
    const auto& tf = j["tf"];
    if (tf.is_string()) {
      s.tf = tf.get<std::string>();
      if (s.tf.empty() || s.tf.find('\0') != std::string::npos) return ju::fileError(what + ".tf must name a preset or a file");
      // A name with a path separator or an extension is a file, relative to the scene's folder.
      const bool file = s.tf.find('/') != std::string::npos || s.tf.find('.') != std::string::npos;
      if (file && !baseDir.empty() && !std::filesystem::path(s.tf).is_absolute())
        s.tf = (std::filesystem::path(baseDir) / s.tf).string();
    } else if (tf.is_array() || tf.is_object()) {
      s.inlineTf = tf;
    } else {
      return ju::fileError(what + ".tf must be a preset name, a file name, an array of points or a preset object");
    }
  }
  if (j.contains("step_mm")) {
    AF_ASSIGN(const double step, ju::getNumber(j, "step_mm", what));
    s.stepMm = step;
  }
  if (j.contains("iso_refine_mm")) { AF_ASSIGN(s.isoRefineMm, ju::getNumber(j, "iso_refine_mm", what)); }
  if (j.contains("early_termination")) { AF_ASSIGN(s.earlyTermination, ju::getNumber(j, "early_termination", what)); }
  if (j.contains("depth_shading")) { AF_ASSIGN(s.depthShading, ju::getNumber(j, "depth_shading", what)); }
  // The ranges at the file, not only once the volume is read (validateRenderSettings again).
  for (const auto& [key, value, range] : {std::tuple{"step_mm", s.stepMm.value_or(kDefaultStepMm), kRayStepMmRange},
                                          std::tuple{"early_termination", s.earlyTermination, kEarlyTerminationRange},
                                          std::tuple{"depth_shading", s.depthShading, kDepthShadingRange},
                                          std::tuple{"iso_refine_mm", s.isoRefineMm, kIsoRefineStepMmRange}})
    AF_TRY(ju::asFileError(checkRange(value, range, what + "." + key)));
  if (j.contains("shading")) { AF_ASSIGN(s.shading, getBool(j, "shading", what)); }
  if (j.contains("skipping")) { AF_ASSIGN(s.skipping, getBool(j, "skipping", what)); }
  if (j.contains("adaptive_bound")) { AF_ASSIGN(s.adaptiveBound, getBool(j, "adaptive_bound", what)); }
  if (j.contains("window")) {
    std::array<double, 2> w{};
    AF_TRY(ju::getNumbers(j, "window", w.data(), 2, what));
    s.window = w;
  }
  if (j.contains("iso")) { AF_ASSIGN(s.iso, ju::getNumber(j, "iso", what)); }
  if (j.contains("cvp_threshold")) { AF_ASSIGN(s.cvpThreshold, ju::getNumber(j, "cvp_threshold", what)); }
  if (j.contains("adaptive")) {
    const auto& ad = j["adaptive"];
    const std::string w = what + ".adaptive";
    if (!ad.is_object()) return ju::fileError(w + " must be an object");
    AF_TRY(ju::checkKeys(ad, {"full_resolution_mm", "max_step_mm", "opacity_correction"}, w));
    s.adaptive.enabled = true;
    s.adaptive.maxStepMm = 4.0 * s.stepMm.value_or(kDefaultStepMm);
    if (ad.contains("full_resolution_mm")) { AF_ASSIGN(s.adaptive.fullResolutionMm, ju::getNumber(ad, "full_resolution_mm", w)); }
    AF_TRY(ju::asFileError(checkRange(s.adaptive.fullResolutionMm, kAdaptiveFullResolutionMmRange, w + ".full_resolution_mm")));
    if (ad.contains("max_step_mm")) { AF_ASSIGN(s.adaptive.maxStepMm, ju::getNumber(ad, "max_step_mm", w)); }
    if (ad.contains("opacity_correction")) { AF_ASSIGN(s.adaptive.opacityCorrection, getBool(ad, "opacity_correction", w)); }
  }
  if (j.contains("clip_planes")) {
    const auto& planes = j["clip_planes"];
    if (!planes.is_array() || planes.size() > 6) return ju::fileError(what + ".clip_planes must be an array of at most 6 planes");
    for (size_t i = 0; i < planes.size(); ++i) {
      const std::string w = what + ".clip_planes[" + std::to_string(i) + "]";
      if (!planes[i].is_object()) return ju::fileError(w + " must be an object");
      AF_TRY(ju::checkKeys(planes[i], {"normal", "offset"}, w));
      if (!planes[i].contains("normal") || !planes[i].contains("offset")) return ju::fileError(w + " needs \"normal\" and \"offset\"");
      HalfSpace h;
      AF_ASSIGN(h.normal, ju::getVec3(planes[i], "normal", w));
      AF_ASSIGN(h.offset, ju::getNumber(planes[i], "offset", w));
      s.clipPlanes.push_back(h);
    }
  }
  return s;
}

nlohmann::json renderSpecToJson(const RenderSpec& s) {
  nlohmann::json j = {{"mode", s.mode},
                      {"method", s.method},
                      {"interpolation", s.interpolation},
                      {"gradient", s.gradient},
                      {"early_termination", s.earlyTermination},
                      {"shading", s.shading},
                      {"depth_shading", s.depthShading},
                      {"skipping", s.skipping},
                      {"adaptive_bound", s.adaptiveBound},
                      {"iso_refine_mm", s.isoRefineMm}};
  j["tf"] = s.inlineTf.is_null() ? nlohmann::json(s.tf) : s.inlineTf;
  if (s.classification) j["classification"] = *s.classification;
  if (s.stepMm) j["step_mm"] = *s.stepMm;
  if (s.window) j["window"] = {(*s.window)[0], (*s.window)[1]};
  if (s.iso) j["iso"] = *s.iso;
  if (s.cvpThreshold) j["cvp_threshold"] = *s.cvpThreshold;
  if (s.adaptive.enabled)
    j["adaptive"] = {{"full_resolution_mm", s.adaptive.fullResolutionMm},
                     {"max_step_mm", s.adaptive.maxStepMm},
                     {"opacity_correction", s.adaptive.opacityCorrection}};
  if (!s.clipPlanes.empty()) {
    nlohmann::json planes = nlohmann::json::array();
    for (const HalfSpace& h : s.clipPlanes)
      planes.push_back({{"normal", {h.normal.x, h.normal.y, h.normal.z}}, {"offset", h.offset}});
    j["clip_planes"] = planes;
  }
  return j;
}

void fitOrbitToVolume(const Volume& volume, geometry::OrbitParams& p, bool centreGiven) {
  Vec3 lo, hi;
  volume.worldBounds(lo, hi);
  if (!centreGiven) p.centerMm = 0.5 * (lo + hi);
  p.fitRadiusMm = 0.5 * glm::length(hi - lo);
}

}  // namespace af::render

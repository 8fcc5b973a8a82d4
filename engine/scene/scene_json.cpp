#include <filesystem>
#include <tuple>
#include <utility>

#include "core/frame_source.h"
#include "geometry/carm_pose_json.h"
#include "geometry/json_util.h"
#include "io/output_file.h"
#include "io/transform_json.h"
#include "scene/scene.h"

namespace af::scene {

namespace ju = geometry::json_util;
namespace fs = std::filesystem;

namespace {

std::string resolve(const std::string& baseDir, const std::string& file) {
  if (file.empty() || fs::path(file).is_absolute() || baseDir.empty()) return file;
  return (fs::path(baseDir) / file).string();
}

// A world position, per component against the pose's position range ("center_mm[0]: ...").
Status checkPosition(const Vec3& v, const std::string& field) {
  const double components[3] = {v.x, v.y, v.z};
  return ju::asFileError(checkEachInRange(components, 3, geometry::kPositionMmRange, field));
}

Result<std::string> getFile(const nlohmann::json& o, const char* key, const std::string& what, const std::string& baseDir) {
  AF_ASSIGN(const std::string name, ju::getFileName(o, key, what));
  return resolve(baseDir, name);
}

Result<RegionBlend> parseRegion(const nlohmann::json& o, const std::string& what, RegionBlend r) {
  AF_TRY(ju::checkKeys(o, {"layer_weight", "fluoro_weight", "processed"}, what));
  if (o.contains("layer_weight")) { AF_ASSIGN(r.layerWeight, ju::getNumber(o, "layer_weight", what)); }
  if (o.contains("fluoro_weight")) { AF_ASSIGN(r.fluoroWeight, ju::getNumber(o, "fluoro_weight", what)); }
  for (const auto& [key, value] : {std::pair{"layer_weight", r.layerWeight}, std::pair{"fluoro_weight", r.fluoroWeight}})
    AF_TRY(ju::asFileError(checkRange(value, kRegionBlendWeightRange, what + "." + key)));
  if (o.contains("processed")) {
    if (!o["processed"].is_boolean()) return ju::fileError(what + ": \"processed\" must be true or false");
    r.useProcessed = o["processed"].get<bool>();
  }
  return r;
}

Result<FluoroBlendSettings> parseBlend(const nlohmann::json& o, const std::string& what) {
  AF_TRY(ju::checkKeys(o, {"background", "vessel", "slab", "temporal_weight", "sharpen", "tint"}, what));
  FluoroBlendSettings b = Scene::defaultBlend();
  const char* names[3] = {"background", "vessel", "slab"};
  for (int r = 0; r < 3; ++r)
    if (o.contains(names[r])) {
      if (!o[names[r]].is_object()) return ju::fileError(what + "." + names[r] + " must be an object");
      AF_ASSIGN(b.regions[size_t(r)], parseRegion(o[names[r]], what + "." + names[r], b.regions[size_t(r)]));
    }
  if (o.contains("temporal_weight")) { AF_ASSIGN(b.temporalWeight, ju::getNumber(o, "temporal_weight", what)); }
  if (o.contains("sharpen")) { AF_ASSIGN(b.sharpenAmount, ju::getNumber(o, "sharpen", what)); }
  if (o.contains("tint")) AF_TRY(ju::getNumbers(o, "tint", b.tint.data(), 3, what));
  if (!(b.temporalWeight > 0.0 && b.temporalWeight <= 1.0)) return ju::fileError(what + ".temporal_weight must be in (0, 1]");
  AF_TRY(ju::asFileError(checkRange(b.sharpenAmount, kSharpenAmountRange, what + ".sharpen")));
  AF_TRY(ju::asFileError(checkEachInRange(b.tint.data(), 3, kFluoroTintRange, what + ".tint")));
  return b;
}

Result<render::TransferFunction> parseTransferFunction(const nlohmann::json& v, const std::string& what) {
  if (v.is_string()) {
    const std::string name = v.get<std::string>();
    if (name == "ct_soft_tissue") return render::TransferFunction::ctSoftTissuePreset();
    if (name == "mr") return render::TransferFunction::mrPreset();
    return ju::fileError(what + ": unknown transfer function preset '" + name + "' (ct_soft_tissue, mr)");
  }
  auto tf = render::TransferFunction::fromJson(v);
  if (!tf.ok()) return tf.error().withContext(what);
  return tf;
}

Result<SoftTissueLayer> parseSoftTissue(const nlohmann::json& o, const std::string& what, const std::string& baseDir) {
  AF_TRY(ju::checkKeys(o, {"file", "moving_from_fixed", "transform_file", "transfer_function", "slab",
                           "samples_per_voxel", "cull_transparent_slices", "preintegrated"}, what));
  SoftTissueLayer s;
  AF_ASSIGN(s.file, getFile(o, "file", what, baseDir));
  if (o.contains("moving_from_fixed") && o.contains("transform_file"))
    return ju::fileError(what + ": give either \"moving_from_fixed\" or \"transform_file\", not both");
  if (o.contains("moving_from_fixed")) {
    AF_ASSIGN(s.movingFromFixed, io::matrixFromJson(o["moving_from_fixed"], what + ".moving_from_fixed"));
    // The same rule as a transform_file: a mirror, scale, shear or singular matrix would render.
    AF_TRY(io::checkRigid(s.movingFromFixed, what + ".moving_from_fixed"));
  }
  if (o.contains("transform_file")) {
    AF_ASSIGN(const std::string transformFile, getFile(o, "transform_file", what, baseDir));
    AF_ASSIGN(s.movingFromFixed, io::readTransformFile(transformFile));
    s.registrationVerdict = io::transformFileVerdict(transformFile);
  }
  if (o.contains("transfer_function")) { AF_ASSIGN(s.transferFunction, parseTransferFunction(o["transfer_function"], what + ".transfer_function")); }
  if (o.contains("slab")) {
    const auto& sl = o["slab"];
    const std::string w = what + ".slab";
    if (!sl.is_object()) return ju::fileError(w + " must be an object");
    AF_TRY(ju::checkKeys(sl, {"center_mm", "normal", "thickness_mm"}, w));
    if (sl.contains("center_mm")) {
      AF_ASSIGN(s.slab.centerMm, ju::getVec3(sl, "center_mm", w));
      AF_TRY(checkPosition(s.slab.centerMm, w + ".center_mm"));
    }
    if (sl.contains("normal")) { AF_ASSIGN(s.slab.normal, ju::getVec3(sl, "normal", w)); }
    if (sl.contains("thickness_mm")) { AF_ASSIGN(s.slab.thicknessMm, ju::getNumber(sl, "thickness_mm", w)); }
    auto valid = render::validateSlab(s.slab);
    if (!valid.ok()) return ju::fileError(w + ": " + valid.error().message);
  }
  if (o.contains("samples_per_voxel")) { AF_ASSIGN(s.samplesPerVoxel, ju::getNumber(o, "samples_per_voxel", what)); }
  AF_TRY(ju::asFileError(checkRange(s.samplesPerVoxel, render::kSlabSamplesPerVoxelRange, what + ".samples_per_voxel")));
  if (o.contains("cull_transparent_slices")) {
    if (!o["cull_transparent_slices"].is_boolean()) return ju::fileError(what + ".cull_transparent_slices must be a boolean");
    s.cullTransparentSlices = o["cull_transparent_slices"].get<bool>();
  }
  if (o.contains("preintegrated")) {
    if (!o["preintegrated"].is_boolean()) return ju::fileError(what + ".preintegrated must be a boolean");
    s.preintegrated = o["preintegrated"].get<bool>();
  }
  return s;
}

Result<VolumeView> parseVolumeView(const nlohmann::json& o, const std::string& what, const std::string& baseDir) {
  if (!o.is_object()) return ju::fileError(what + " must be an object");
  AF_TRY(ju::checkKeys(o, {"file", "camera", "width", "height", "render"}, what));
  VolumeView v;
  AF_ASSIGN(v.file, getFile(o, "file", what, baseDir));
  int width = 512, height = 512;
  if (o.contains("width")) { AF_ASSIGN(width, ju::getInt(o["width"], what + ".width")); }
  if (o.contains("height")) { AF_ASSIGN(height, ju::getInt(o["height"], what + ".height")); }
  AF_TRY(ju::asFileError(checkRange(width, geometry::kCameraPxRange, what + ".width")));
  AF_TRY(ju::asFileError(checkRange(height, geometry::kCameraPxRange, what + ".height")));
  v.orbit.width = v.endoscope.width = width;
  v.orbit.height = v.endoscope.height = height;
  if (o.contains("camera")) {
    const auto& c = o["camera"];
    const std::string w = what + ".camera";
    if (c.is_string() && c.get<std::string>() == "carm") {
      v.camera = ViewCamera::Carm;
    } else if (c.is_object() && c.size() == 1 && c.contains("orbit")) {
      const auto& b = c["orbit"];
      const std::string wo = w + ".orbit";
      if (!b.is_object()) return ju::fileError(wo + " must be an object");
      AF_TRY(ju::checkKeys(b, {"azimuth_deg", "elevation_deg", "roll_deg", "fov_deg", "distance_mm", "center_mm",
                               "orthographic"}, wo));
      geometry::OrbitParams& p = v.orbit;
      if (b.contains("azimuth_deg")) { AF_ASSIGN(p.azimuthDeg, ju::getNumber(b, "azimuth_deg", wo)); }
      if (b.contains("elevation_deg")) { AF_ASSIGN(p.elevationDeg, ju::getNumber(b, "elevation_deg", wo)); }
      if (b.contains("roll_deg")) { AF_ASSIGN(p.rollDeg, ju::getNumber(b, "roll_deg", wo)); }
      if (b.contains("fov_deg")) { AF_ASSIGN(p.fovDeg, ju::getNumber(b, "fov_deg", wo)); }
      if (b.contains("distance_mm")) { AF_ASSIGN(p.distanceMm, ju::getNumber(b, "distance_mm", wo)); }
      if (b.contains("center_mm")) {
        AF_ASSIGN(p.centerMm, ju::getVec3(b, "center_mm", wo));
        AF_TRY(checkPosition(p.centerMm, wo + ".center_mm"));
        v.orbitCentreGiven = true;
      }
      if (b.contains("orthographic")) {
        if (!b["orthographic"].is_boolean()) return ju::fileError(wo + ".orthographic must be true or false");
        p.orthographic = b["orthographic"].get<bool>();
      }
      v.camera = ViewCamera::Orbit;
    } else if (c.is_object() && c.size() == 1 && c.contains("endoscope")) {
      const auto& b = c["endoscope"];
      const std::string we = w + ".endoscope";
      if (!b.is_object()) return ju::fileError(we + " must be an object");
      AF_TRY(ju::checkKeys(b, {"eye_mm", "dir", "up", "fov_deg", "near_mm"}, we));
      if (!b.contains("eye_mm") || !b.contains("dir")) return ju::fileError(we + " needs \"eye_mm\" and \"dir\"");
      geometry::PinholeParams& p = v.endoscope;
      AF_ASSIGN(p.eyeMm, ju::getVec3(b, "eye_mm", we));
      AF_TRY(checkPosition(p.eyeMm, we + ".eye_mm"));
      AF_ASSIGN(p.direction, ju::getVec3(b, "dir", we));
      if (b.contains("up")) { AF_ASSIGN(p.up, ju::getVec3(b, "up", we)); }
      if (b.contains("fov_deg")) { AF_ASSIGN(p.fovDeg, ju::getNumber(b, "fov_deg", we)); }
      if (b.contains("near_mm")) { AF_ASSIGN(p.nearMm, ju::getNumber(b, "near_mm", we)); }
      // The options' ranges (endoscope --fov-deg, --near-mm), named by key.
      for (const auto& [key, value, range] : {std::tuple{"fov_deg", p.fovDeg, geometry::kFovDegRange},
                                              std::tuple{"near_mm", p.nearMm, geometry::kNearMmRange}})
        AF_TRY(ju::asFileError(checkRange(value, range, we + "." + key)));
      auto check = geometry::PinholeCamera::create(p);
      if (!check.ok()) return ju::fileError(we + ": " + check.error().message);
      v.camera = ViewCamera::Endoscope;
    } else {
      return ju::fileError(w + " must be \"carm\", {\"orbit\": {...}} or {\"endoscope\": {...}}");
    }
  }
  if (v.camera == ViewCamera::Orbit) {
    geometry::OrbitParams probe = v.orbit;  // the ranges, checked before any volume is read
    probe.fitRadiusMm = 1.0;
    auto check = geometry::makeOrbitCamera(probe);
    if (!check.ok()) return ju::fileError(what + ".camera.orbit: " + check.error().message);
  }
  if (o.contains("render")) { AF_ASSIGN(v.render, render::renderSpecFromJson(o["render"], what + ".render", baseDir)); }
  return v;
}

}  // namespace

FluoroBlendSettings Scene::defaultBlend() {
  // Seed 000 figure 3: the vessel region gets the sharpened, temporally smoothed frame over the
  // mesh colour; the background keeps the frame at reduced intensity; over the slab the
  // fluoroscopy is dimmed so the soft tissue reads.
  FluoroBlendSettings b;
  b.regions[size_t(FusionRegion::Background)] = {0.0, 0.7, false};
  b.regions[size_t(FusionRegion::Vessel)] = {0.55, 0.6, true};
  b.regions[size_t(FusionRegion::Slab)] = {1.0, 0.25, false};
  b.temporalWeight = 0.5;
  b.sharpenAmount = 1.0;
  return b;
}

Result<Scene> sceneFromJson(const nlohmann::json& j, const std::string& src, const std::string& baseDir) {
  if (!j.is_object()) return ju::fileError(src + ": a scene must be a JSON object");
  AF_TRY(ju::checkKeys(j, {"carm", "mesh", "soft_tissue", "fluoro", "blend", "volume_view"}, src));
  Scene s;
  if (!j.contains("carm")) return ju::fileError(src + ": \"carm\" (the C-arm pose) is required");
  AF_ASSIGN(geometry::CarmPoseFile pose, geometry::carmPoseFromJson(j["carm"], src + " carm", baseDir));
  s.carm = pose.pose;
  s.calibrationFile = pose.calibrationPath;
  if (j.contains("mesh")) {
    const auto& m = j["mesh"];
    const std::string what = src + " mesh";
    if (!m.is_object()) return ju::fileError(what + " must be an object");
    AF_TRY(ju::checkKeys(m, {"file", "rgb", "ambient"}, what));
    MeshLayer layer;
    AF_ASSIGN(layer.file, getFile(m, "file", what, baseDir));
    if (m.contains("rgb")) AF_TRY(ju::getNumbers(m, "rgb", layer.rgb.data(), 3, what));
    if (m.contains("ambient")) { AF_ASSIGN(layer.ambient, ju::getNumber(m, "ambient", what)); }
    AF_TRY(ju::asFileError(checkEachInRange(layer.rgb.data(), 3, kMeshColourRange, what + ".rgb")));
    AF_TRY(ju::asFileError(checkRange(layer.ambient, kMeshAmbientRange, what + ".ambient")));
    s.mesh = layer;
  }
  if (j.contains("soft_tissue")) {
    if (!j["soft_tissue"].is_object()) return ju::fileError(src + " soft_tissue must be an object");
    AF_ASSIGN(s.softTissue, parseSoftTissue(j["soft_tissue"], src + " soft_tissue", baseDir));
  }
  if (j.contains("volume_view")) { AF_ASSIGN(s.volumeView, parseVolumeView(j["volume_view"], src + " volume_view", baseDir)); }
  if (j.contains("fluoro")) {
    const auto& f = j["fluoro"];
    const std::string what = src + " fluoro";
    if (!f.is_object()) return ju::fileError(what + " must be an object");
    AF_TRY(ju::checkKeys(f, {"file", "fps"}, what));
    FluoroLayer layer;
    AF_ASSIGN(layer.file, getFile(f, "file", what, baseDir));
    if (f.contains("fps")) { AF_ASSIGN(layer.framesPerSecond, ju::getNumber(f, "fps", what)); }
    AF_TRY(ju::asFileError(checkRange(layer.framesPerSecond, kFramesPerSecondRange, what + ".fps")));
    s.fluoro = layer;
  }
  if (j.contains("blend")) {
    if (!j["blend"].is_object()) return ju::fileError(src + " blend must be an object");
    AF_ASSIGN(s.blend, parseBlend(j["blend"], src + " blend"));
  }
  return s;
}

Result<Scene> loadScene(const std::string& path) {
  AF_ASSIGN(std::string text, ju::readTextFile(path));
  auto json = ju::parseJson(text);
  if (!json.ok()) return json.error().withContext("scene '" + path + "'");
  return sceneFromJson(*json, "scene '" + path + "'", fs::path(path).parent_path().string());
}

nlohmann::json sceneToJson(const Scene& s) {
  nlohmann::json j;
  j["carm"] = geometry::carmPoseToJson(s.carm, s.calibrationFile);
  if (s.mesh) j["mesh"] = {{"file", s.mesh->file}, {"rgb", s.mesh->rgb}, {"ambient", s.mesh->ambient}};
  if (s.softTissue) {
    const SoftTissueLayer& t = *s.softTissue;
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : toRowMajor(t.movingFromFixed)) rows.push_back({r[0], r[1], r[2], r[3]});
    j["soft_tissue"] = {{"file", t.file},
                        {"moving_from_fixed", rows},
                        {"transfer_function", t.transferFunction.toJson()},
                        {"slab", {{"center_mm", {t.slab.centerMm.x, t.slab.centerMm.y, t.slab.centerMm.z}},
                                  {"normal", {t.slab.normal.x, t.slab.normal.y, t.slab.normal.z}},
                                  {"thickness_mm", t.slab.thicknessMm}}},
                        {"samples_per_voxel", t.samplesPerVoxel},
                        {"cull_transparent_slices", t.cullTransparentSlices},
                        {"preintegrated", t.preintegrated}};
  }
  if (s.fluoro) j["fluoro"] = {{"file", s.fluoro->file}, {"fps", s.fluoro->framesPerSecond}};
  nlohmann::json blend;
  const char* names[3] = {"background", "vessel", "slab"};
  for (int r = 0; r < 3; ++r)
    blend[names[r]] = {{"layer_weight", s.blend.regions[size_t(r)].layerWeight},
                       {"fluoro_weight", s.blend.regions[size_t(r)].fluoroWeight},
                       {"processed", s.blend.regions[size_t(r)].useProcessed}};
  blend["temporal_weight"] = s.blend.temporalWeight;
  blend["sharpen"] = s.blend.sharpenAmount;
  blend["tint"] = s.blend.tint;
  j["blend"] = blend;
  if (s.volumeView) {
    const VolumeView& v = *s.volumeView;
    nlohmann::json view = {{"file", v.file}, {"width", v.orbit.width}, {"height", v.orbit.height},
                           {"render", render::renderSpecToJson(v.render)}};
    auto vec = [](const Vec3& x) { return nlohmann::json::array({x.x, x.y, x.z}); };
    if (v.camera == ViewCamera::Carm) {
      view["camera"] = "carm";
    } else if (v.camera == ViewCamera::Orbit) {
      nlohmann::json o = {{"azimuth_deg", v.orbit.azimuthDeg}, {"elevation_deg", v.orbit.elevationDeg},
                          {"roll_deg", v.orbit.rollDeg},       {"fov_deg", v.orbit.fovDeg},
                          {"distance_mm", v.orbit.distanceMm}, {"orthographic", v.orbit.orthographic}};
      if (v.orbitCentreGiven) o["center_mm"] = vec(v.orbit.centerMm);
      view["camera"] = {{"orbit", o}};
    } else {
      view["camera"] = {{"endoscope", {{"eye_mm", vec(v.endoscope.eyeMm)}, {"dir", vec(v.endoscope.direction)},
                                       {"up", vec(v.endoscope.up)}, {"fov_deg", v.endoscope.fovDeg},
                                       {"near_mm", v.endoscope.nearMm}}}};
    }
    j["volume_view"] = view;
  }
  return j;
}

Status saveScene(const Scene& scene, const std::string& path) {
  return io::writeFileAtomically(path, sceneToJson(scene).dump(2) + "\n");
}

}  // namespace af::scene

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "geometry/calibration_json.h"
#include "geometry/carm_pose_json.h"
#include "support/read_fault_walk.h"
#include "io/image_io.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"
#include "support/test_paths.h"

using namespace af;

namespace {
nlohmann::json minimalScene() {
  return nlohmann::json::parse(R"({
    "carm": {"primary_deg": 30, "secondary_deg": -10, "sid_mm": 1200, "sod_mm": 800,
             "detector_px": [256, 256], "pixel_mm": 0.6},
    "mesh": {"file": "vessels.ply", "rgb": [0.9, 0.1, 0.1]},
    "soft_tissue": {"file": "ct.nii.gz", "transfer_function": "ct_soft_tissue",
                    "moving_from_fixed": [[1,0,0,5],[0,1,0,-3],[0,0,1,2],[0,0,0,1]],
                    "slab": {"center_mm": [0, 10, 0], "normal": [0, 1, 0], "thickness_mm": 15}},
    "fluoro": {"file": "frames", "fps": 30},
    "blend": {"vessel": {"layer_weight": 0.4, "fluoro_weight": 0.8, "processed": true}, "sharpen": 2.0}
  })");
}
}  // namespace

TEST_CASE("scene JSON parses every section and resolves paths against the scene folder", "[scene]") {
  auto s = scene::sceneFromJson(minimalScene(), "test scene", "/data/case1");
  REQUIRE(s.ok());
  CHECK(s->carm.primaryDeg == 30.0);
  CHECK(s->carm.detectorWidthPx == 256);
  REQUIRE(s->mesh);
  CHECK(s->mesh->file == "/data/case1/vessels.ply");
  REQUIRE(s->softTissue);
  CHECK(s->softTissue->file == "/data/case1/ct.nii.gz");
  CHECK(s->softTissue->movingFromFixed[3][0] == 5.0);  // row-major [0][3] is the x translation
  CHECK(s->softTissue->slab.thicknessMm == 15.0);
  REQUIRE(s->fluoro);
  CHECK(s->fluoro->framesPerSecond == 30.0);
  CHECK(s->blend.regions[1].layerWeight == 0.4);
  CHECK(s->blend.regions[1].useProcessed);
  CHECK(s->blend.sharpenAmount == 2.0);
  // Unset sections keep the defaults.
  CHECK(s->blend.regions[0].fluoroWeight == scene::Scene::defaultBlend().regions[0].fluoroWeight);
}

TEST_CASE("scene JSON round-trips through save and load", "[scene]") {
  const std::string dir = test::makeTempDir("scene");
  auto s = scene::sceneFromJson(minimalScene(), "test scene", dir).value();
  const std::string path = dir + "/scene.json";
  REQUIRE(scene::saveScene(s, path).ok());
  auto back = scene::loadScene(path);
  REQUIRE(back.ok());
  CHECK(back->carm.secondaryDeg == -10.0);
  CHECK(back->softTissue->file == s.softTissue->file);
  CHECK(back->softTissue->transferFunction.table() == s.softTissue->transferFunction.table());
  CHECK(back->softTissue->movingFromFixed == s.softTissue->movingFromFixed);
  CHECK(back->blend.regions[1].fluoroWeight == s.blend.regions[1].fluoroWeight);
}

TEST_CASE("bad scenes are refused with a message naming the problem", "[scene]") {
  auto expectError = [](nlohmann::json j, const std::string& fragment) {
    auto s = scene::sceneFromJson(j, "bad scene", "");
    REQUIRE_FALSE(s.ok());
    INFO(s.error().message);
    CHECK(s.error().message.find(fragment) != std::string::npos);
  };
  nlohmann::json j = minimalScene();
  j["mesh"]["colour"] = {1, 0, 0};
  expectError(j, "colour");
  j = minimalScene();
  j.erase("carm");
  expectError(j, "carm");
  j = minimalScene();
  j["soft_tissue"]["slab"]["thickness_mm"] = -2;
  expectError(j, "thickness");
  j = minimalScene();
  j["soft_tissue"]["slab"]["normal"] = {0, 0, 0};
  expectError(j, "normal");
  j = minimalScene();
  j["soft_tissue"]["transfer_function"] = "rainbow";
  expectError(j, "rainbow");
  j = minimalScene();
  j["soft_tissue"]["moving_from_fixed"][3] = {0, 0, 1, 1};
  expectError(j, "last row");
  j = minimalScene();
  j["blend"]["temporal_weight"] = 0;
  expectError(j, "temporal_weight");
  j = minimalScene();
  j["carm"]["sod_mm"] = 1300;
  expectError(j, "sod");
  j = minimalScene();
  j["fluoro"]["fps"] = 0;
  expectError(j, "fps");
  CHECK_FALSE(scene::loadScene("/nonexistent/scene.json").ok());
}

TEST_CASE("change tracking separates 3-D layer changes from blend-only changes", "[scene]") {
  scene::Scene s = scene::sceneFromJson(minimalScene(), "t", "").value();
  const scene::SceneRevisions before = s.revisions();
  FluoroBlendSettings b = s.blend;
  b.sharpenAmount = 0.5;
  s.setBlend(b);
  CHECK_FALSE(s.revisions().layersDifferFrom(before));  // only the fluoroscopy blend reruns
  geometry::CarmPose pose = s.carm;
  pose.primaryDeg += 1.0;
  s.setCarm(pose);
  CHECK(s.revisions().layersDifferFrom(before));
  const scene::SceneRevisions afterCarm = s.revisions();
  render::Slab slab = s.softTissue->slab;
  slab.centerMm.y += 2.0;
  s.setSlab(slab);
  CHECK(s.revisions().layersDifferFrom(afterCarm));
  CHECK(s.revisions().slab == afterCarm.slab + 1);
}

TEST_CASE("read faults: scene, pose and calibration files report each failed read as an IoError", "[scene][faults]") {
  const std::string dir = test::makeTempDir("scene-read-faults");
  auto s = scene::sceneFromJson(minimalScene(), "test scene", dir).value();
  REQUIRE(scene::saveScene(s, dir + "/scene.json").ok());
  test::walkReadFaults("scene", dir + "/scene.json", [&] { return scene::loadScene(dir + "/scene.json"); });
  REQUIRE(geometry::saveCarmPose(dir + "/pose.json", s.carm).ok());
  test::walkReadFaults("C-arm pose", dir + "/pose.json", [&] { return geometry::loadCarmPose(dir + "/pose.json"); });
  const std::string calibration = std::string(AF_SOURCE_DIR) + "/assets/calibration/sample_calibration.json";
  test::walkReadFaults("calibration", calibration, [&] { return geometry::loadCalibration(calibration); });
}

TEST_CASE("an inline moving_from_fixed must be rigid, as a transform_file must", "[scene]") {
  // Issue 18: the inline matrix was checked for finiteness only, so these rendered.
  const std::pair<const char*, nlohmann::json> cases[] = {
      {"is a mirror", {{-1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}},
      {"not a rotation", {{1.5, 0, 0, 0}, {0, 1.5, 0, 0}, {0, 0, 1.5, 0}, {0, 0, 0, 1}}},  // scale
      {"not a rotation", {{1, 0.3, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}},      // shear
      {"is singular", {{1, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}},
  };
  for (const auto& [fragment, matrix] : cases) {
    nlohmann::json j = minimalScene();
    j["soft_tissue"]["moving_from_fixed"] = matrix;
    auto s = scene::sceneFromJson(j, "bad scene", "");
    INFO(matrix.dump() << ": " << (s.ok() ? "accepted" : s.error().message));
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.error().message, Catch::Contains("soft_tissue.moving_from_fixed is not a rigid transform") &&
                                      Catch::Contains(fragment) && Catch::Contains("determinant"));
  }
  // A rotation with a translation stays fine.
  nlohmann::json j = minimalScene();
  j["soft_tissue"]["moving_from_fixed"] = {{0, -1, 0, 5}, {1, 0, 0, 0}, {0, 0, 1, -3}, {0, 0, 0, 1}};
  CHECK(scene::sceneFromJson(j, "scene", "").ok());
}

TEST_CASE("unknown keys in transfer-function points are errors, as scene.h promises", "[scene]") {
  nlohmann::json j = minimalScene();
  j["soft_tissue"]["transfer_function"] = {{{"value", 0}, {"rgb", {0, 0, 0}}, {"extinction_per_mm", 0}},
                                           {{"value", 100}, {"rgb", {1, 1, 1}}, {"opacity", 0.5}}};
  auto s = scene::sceneFromJson(j, "bad scene", "");
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error().message, Catch::Contains("transfer_function") && Catch::Contains("transfer function point 1") &&
                                    Catch::Contains("unknown key 'opacity'"));
  auto direct = render::TransferFunction::fromJson(j["soft_tissue"]["transfer_function"]);
  REQUIRE_FALSE(direct.ok());
  CHECK(direct.error().code == ErrorCode::InvalidFile);
  j["soft_tissue"]["transfer_function"][1].erase("opacity");
  CHECK(scene::sceneFromJson(j, "scene", "").ok());
}

TEST_CASE("a file name holding a NUL character is refused, not cut at the NUL", "[scene]") {
  const std::string nul("vessels.ply\0.txt", 16);
  for (const char* section : {"mesh", "soft_tissue", "fluoro"}) {
    nlohmann::json j = minimalScene();
    j[section]["file"] = nul;
    auto s = scene::sceneFromJson(j, "bad scene", "");
    INFO(section);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.error().message, Catch::Contains("holds a NUL character") && Catch::Contains("vessels.ply\\u0000.txt"));
  }
  nlohmann::json j = minimalScene();
  j["soft_tissue"].erase("moving_from_fixed");
  j["soft_tissue"]["transform_file"] = nul;
  CHECK_FALSE(scene::sceneFromJson(j, "bad scene", "").ok());
  j = minimalScene();
  j["carm"]["calibration"] = nul;
  auto pose = scene::sceneFromJson(j, "bad scene", "");
  REQUIRE_FALSE(pose.ok());
  CHECK_THAT(pose.error().message, Catch::Contains("'calibration'") && Catch::Contains("holds a NUL character"));
}

TEST_CASE("a fluoroscopy frame must be the detector's size, checked from its header first", "[scene]") {
  const std::string dir = test::makeTempDir("scene-frame");
  REQUIRE(io::writePng(Image(4, 2), dir + "/small.png", {0.0, 1.0}).ok());
  nlohmann::json j = minimalScene();
  j.erase("mesh");
  j.erase("soft_tissue");
  j["fluoro"] = {{"file", "small.png"}};
  const auto s = scene::sceneFromJson(j, "scene", dir).value();
  const auto small = scene::loadSceneResources(s);
  REQUIRE_FALSE(small.ok());
  CHECK_THAT(small.error().message, Catch::Contains(dir + "/small.png") && Catch::Contains("4 x 2 px") &&
                                        Catch::Contains("256 x 256 px") && Catch::Contains("the scene's C-arm detector"));
  // 20000 x 20000 claimed by a 700-byte file: refused before a pixel buffer exists.
  j["fluoro"]["file"] = test::testDataDir() + "/bad_frames/frame_png_20000x20000.png";
  const auto bomb = scene::loadSceneResources(scene::sceneFromJson(j, "scene", dir).value());
  REQUIRE_FALSE(bomb.ok());
  CHECK_THAT(bomb.error().message, Catch::Contains("is 20000 x 20000 px") && Catch::Contains("refused before decoding"));
}

TEST_CASE("a scene's volume view selects every method of the volume renderer and round-trips", "[scene][volume-view]") {
  nlohmann::json j = minimalScene();
  j["volume_view"] = nlohmann::json::parse(R"({
    "file": "angio.nii.gz", "width": 64, "height": 48,
    "camera": {"orbit": {"azimuth_deg": 30, "elevation_deg": 10, "fov_deg": 25, "center_mm": [1, 2, 3]}},
    "render": {"mode": "dvr", "method": "slicing", "classification": "preintegrated", "interpolation": "cubic",
               "tf": "tf/vessels.json", "step_mm": 0.8, "shading": true, "depth_shading": 0.3, "iso_refine_mm": 0.2,
               "clip_planes": [{"normal": [0, 0, 1], "offset": 5}]}
  })");
  const std::string dir = test::makeTempDir("scene-volume-view");
  auto s = scene::sceneFromJson(j, "test scene", dir);
  REQUIRE(s.ok());
  REQUIRE(s->volumeView);
  const scene::VolumeView& v = *s->volumeView;
  CHECK(v.file == dir + "/angio.nii.gz");
  CHECK(v.camera == scene::ViewCamera::Orbit);
  CHECK(v.orbit.azimuthDeg == 30.0);
  CHECK(v.orbit.width == 64);
  CHECK(v.orbitCentreGiven);
  CHECK(v.render.method == "slicing");
  CHECK(v.render.classification == "preintegrated");
  CHECK(v.render.tf == dir + "/tf/vessels.json");  // a TF file, relative to the scene's folder
  CHECK(v.render.isoRefineMm == 0.2);
  REQUIRE(v.render.clipPlanes.size() == 1);
  CHECK(v.render.clipPlanes[0].offset == 5.0);
  REQUIRE(scene::saveScene(*s, dir + "/scene.json").ok());
  auto back = scene::loadScene(dir + "/scene.json");
  REQUIRE(back.ok());
  REQUIRE(back->volumeView);
  CHECK(render::renderSpecToJson(back->volumeView->render) == render::renderSpecToJson(v.render));
  CHECK(back->volumeView->orbit.elevationDeg == 10.0);
  // The C-arm and the endoscope.
  j["volume_view"]["camera"] = "carm";
  CHECK(scene::sceneFromJson(j, "s", dir)->volumeView->camera == scene::ViewCamera::Carm);
  j["volume_view"]["camera"] = nlohmann::json::parse(R"({"endoscope": {"eye_mm": [0, 0, 0], "dir": [0, 1, 0], "fov_deg": 70}})");
  auto e = scene::sceneFromJson(j, "s", dir);
  REQUIRE(e.ok());
  CHECK(e->volumeView->endoscope.fovDeg == 70.0);
}

TEST_CASE("bad volume views are refused naming the field", "[scene][volume-view]") {
  auto expectError = [](const std::string& view, const std::string& fragment) {
    nlohmann::json j = minimalScene();
    j["volume_view"] = nlohmann::json::parse(view);
    auto s = scene::sceneFromJson(j, "bad scene", "");
    REQUIRE_FALSE(s.ok());
    INFO(s.error().message);
    CHECK(s.error().message.find(fragment) != std::string::npos);
  };
  expectError(R"({"camera": "carm"})", "file");
  expectError(R"({"file": "a.nii", "colour": 1})", "colour");
  expectError(R"({"file": "a.nii", "camera": "side"})", "camera");
  expectError(R"({"file": "a.nii", "width": 0})", "width");
  expectError(R"({"file": "a.nii", "camera": {"orbit": {"fov_deg": 200}}})", "fov_deg: 200 is outside the valid range [0.1, 170] deg");
  expectError(R"({"file": "a.nii", "camera": {"endoscope": {"eye_mm": [0, 0, 0], "dir": [0, 0, 0]}}})", "endoscope");
  expectError(R"({"file": "a.nii", "camera": {"endoscope": {"dir": [0, 1, 0]}}})", "eye_mm");
  expectError(R"({"file": "a.nii", "render": {"mode": 3}})", "mode");
  expectError(R"({"file": "a.nii", "render": {"glow": true}})", "glow");
  expectError(R"({"file": "a.nii", "render": {"step_mm": "fine"}})", "step_mm");
  expectError(R"({"file": "a.nii", "render": {"iso_refine_mm": -0.1}})", "iso_refine_mm");
  expectError(R"({"file": "a.nii", "render": {"tf": 7}})", "tf");
  expectError(R"({"file": "a.nii", "render": {"clip_planes": [{"normal": [0, 0, 1]}]}})", "offset");
  expectError(R"({"file": "a.nii", "render": {"adaptive": {"near": 2}}})", "near");
}

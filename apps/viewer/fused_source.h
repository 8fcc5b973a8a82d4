// What the viewer shows, from the phantom session (the default) or from any scene file
// (--scene, engine/scene): the fused view's layers, C-arm pose, calibration, blend settings and
// fluoroscopy frames, and the volume the volume views (volume rendering, MPR, angioscopy)
// show: the scene's "volume_view" volume (with its camera and render settings), else its
// soft-tissue volume; the phantom session's 3DRA volume.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/session/phantom_session.h"
#include "geometry/calibration.h"
#include "render/fusion_renderer.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"

namespace af::vk {
class Context;
}

namespace af::app {

struct FusedInputs {
  const Mesh* mesh = nullptr;         // null: no mesh layer
  const Mesh* previewMesh = nullptr;  // moving frames (the full mesh when there is no preview)
  std::array<double, 3> meshRgb{0.85, 0.12, 0.1};
  double meshAmbient = 0.3;
  std::optional<render::SoftTissueLayer> softTissue;  // its volume points into the source
  geometry::CarmPose pose;
  const geometry::CalibrationTable* calibration = nullptr;
  FluoroBlendSettings blend = scene::Scene::defaultBlend();
  std::vector<Image> fluoroFrames;  // at least one (black without a fluoroscopy layer); streams loop
  double fluoroFps = 15.0;
  bool registrationUnconfirmed = false;
};

struct VolumeInputs {
  const Volume* volume = nullptr;  // null: the volume views are not available
  std::string name;                // for the panels and messages
  std::optional<scene::VolumeView> view;  // a scene's volume_view: its camera and render spec
};

// Owns whatever the inputs point into.
class ViewerSource {
 public:
  // ctx: the device the phantom is simulated on (nothing of the source stays on it).
  static Result<std::unique_ptr<ViewerSource>> phantom(const vk::Context& ctx, const std::string& size, int width,
                                                       int height, double fps);
  // Errors name the scene file and the problem.
  static Result<std::unique_ptr<ViewerSource>> fromScene(const std::string& path);

  const FusedInputs& fused() const { return fused_; }
  const VolumeInputs& volume() const { return volume_; }
  std::string describe() const { return description_; }

 private:
  ViewerSource() = default;
  std::unique_ptr<PhantomSession> session_;
  std::optional<scene::Scene> scene_;
  scene::SceneResources resources_;
  std::optional<Volume> viewVolume_;
  FusedInputs fused_;
  VolumeInputs volume_;
  std::string description_;
};

}  // namespace af::app

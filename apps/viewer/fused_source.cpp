#include "apps/viewer/fused_source.h"

#include <filesystem>

#include "apps/session/frame_helpers.h"
#include "io/volume_reader.h"

namespace af::app {

namespace {
constexpr int kLoopedFrames = 16;  // the fluoroscopy frames kept in memory; the stream loops over them
}  // namespace

Result<std::unique_ptr<ViewerSource>> ViewerSource::phantom(const vk::Context& ctx, const std::string& size, int width,
                                                            int height, double fps) {
  std::unique_ptr<ViewerSource> s(new ViewerSource());
  PhantomSessionOptions so;
  so.gridSize = size == "seed" ? 256 : 128;
  so.detectorWidthPx = width;
  so.detectorHeightPx = height;
  so.fluoroFrames = kLoopedFrames;
  so.framesPerSecond = fps;
  AF_ASSIGN(s->session_, buildPhantomSession(ctx, so));
  PhantomSession& p = *s->session_;
  AF_ASSIGN(s->fused_.fluoroFrames, simulateFluoroFrames(p, so.fluoroFrames));
  // The frames are made: the simulator and its renderer go with the device they were made on
  // (the source outlives the window's device, which the viewer may re-create).
  p.fluoro.reset();
  s->fused_.mesh = &p.vessels.mesh;
  s->fused_.previewMesh = &p.previewMesh;
  s->fused_.softTissue = p.softTissueLayer();
  s->fused_.pose = p.pose;
  s->fused_.fluoroFps = fps;
  s->fused_.registrationUnconfirmed = p.registrationUnconfirmed;
  s->volume_.volume = &p.angio.volume;
  s->volume_.name = "phantom 3DRA (" + std::to_string(so.gridSize) + "^3)";
  s->description_ = "phantom session (" + size + ")";
  return s;
}

Result<std::unique_ptr<ViewerSource>> ViewerSource::fromScene(const std::string& path) {
  std::unique_ptr<ViewerSource> s(new ViewerSource());
  AF_ASSIGN(scene::Scene sc, scene::loadScene(path));
  s->scene_ = std::move(sc);
  const scene::Scene& scene = *s->scene_;
  AF_ASSIGN(s->resources_, scene::loadSceneResources(scene));
  scene::SceneResources& r = s->resources_;
  FusedInputs& f = s->fused_;
  if (scene.mesh && r.mesh) {
    f.mesh = f.previewMesh = &*r.mesh;
    f.meshRgb = scene.mesh->rgb;
    f.meshAmbient = scene.mesh->ambient;
  }
  if (scene.softTissue && r.softTissue) {
    f.softTissue = scene::softTissueLayerOf(*scene.softTissue, *r.softTissue);
    f.registrationUnconfirmed = scene.softTissue->registrationUnconfirmed();
  }
  f.pose = scene.carm;
  f.calibration = r.calibration ? &*r.calibration : nullptr;
  f.blend = scene.blend;
  if (scene.fluoro) f.fluoroFps = scene.fluoro->framesPerSecond;
  if (r.stillFrame) f.fluoroFrames.push_back(*r.stillFrame);
  while (r.fluoro && int(f.fluoroFrames.size()) < kLoopedFrames) {
    AF_ASSIGN(std::optional<FluoroFrame> next, r.fluoro->next());
    if (!next) break;
    f.fluoroFrames.push_back(std::move(next->image));
  }
  if (f.fluoroFrames.empty()) f.fluoroFrames.emplace_back(scene.carm.detectorWidthPx, scene.carm.detectorHeightPx);

  VolumeInputs& v = s->volume_;
  if (scene.volumeView) {
    auto volume = io::readVolume(scene.volumeView->file);
    if (!volume.ok()) return volume.error().withContext("scene '" + path + "': volume_view");
    s->viewVolume_ = std::move(volume).value();
    v.volume = &*s->viewVolume_;
    v.name = std::filesystem::path(scene.volumeView->file).filename().string();
    v.view = scene.volumeView;
  } else if (f.softTissue) {
    v.volume = f.softTissue->volume;
    v.name = std::filesystem::path(scene.softTissue->file).filename().string();
  }
  s->description_ = "scene " + path;
  return s;
}

}  // namespace af::app

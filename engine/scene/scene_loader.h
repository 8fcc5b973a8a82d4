// Loading a scene's resources (mesh, soft-tissue volume, calibration, fluoroscopy source) and
// rendering it frame by frame with change tracking: a frame re-renders the 3-D layers only when
// the C-arm, slab, transfer function or a layer changed since the last frame.
#pragma once

#include <memory>
#include <optional>

#include "core/frame_source.h"
#include "core/mesh.h"
#include "core/volume.h"
#include "geometry/calibration.h"
#include "geometry/camera.h"
#include "geometry/carm_geometry.h"
#include "render/fusion_renderer.h"
#include "render/volume/render_spec.h"
#include "scene/scene.h"

namespace af::vk {
class Context;
}

namespace af::scene {

struct SceneResources {
  std::optional<Mesh> mesh;
  std::optional<Volume> softTissue;
  std::optional<geometry::CalibrationTable> calibration;
  std::unique_ptr<FrameSource> fluoro;  // folder of frames or a video
  std::optional<Image> stillFrame;      // a single fluoroscopy image file
};

Result<SceneResources> loadSceneResources(const Scene& scene);
// The fusion renderer's soft-tissue layer of the scene's, on its loaded volume.
render::SoftTissueLayer softTissueLayerOf(const SoftTissueLayer& layer, const Volume& volume);

// The scene's volume view, ready to render with render::VolumeRenderer: its volume, its camera
// (the C-arm pose with the scene's calibration, the orbit about the volume, or the endoscope) and
// its settings, resolved as `vr` resolves its options (render/volume/render_spec.h).
struct VolumeViewSetup {
  Volume volume;
  std::unique_ptr<geometry::Camera> camera;
  render::ResolvedRender render;
};
Result<VolumeViewSetup> loadVolumeView(const Scene& scene, const SceneResources& resources);

class SceneRenderer {
 public:
  // The renderer's size is the C-arm detector's.
  static Result<std::unique_ptr<SceneRenderer>> create(const vk::Context& ctx, const Scene& scene,
                                                       const SceneResources& resources);
  // One frame: a null fluoroFrame keeps the previous one.
  Result<render::FusionFrame> renderFrame(const Scene& scene, const Image* fluoroFrame);
  render::FusionRenderer& fusion() { return *fusion_; }
  const geometry::CarmGeometry& geometry() const { return geometry_; }

 private:
  std::unique_ptr<render::FusionRenderer> fusion_;
  const SceneResources* resources_ = nullptr;
  geometry::CarmGeometry geometry_;
  std::optional<SceneRevisions> last_;
};

}  // namespace af::scene

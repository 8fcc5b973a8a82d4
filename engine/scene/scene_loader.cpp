#include "scene/scene_loader.h"

#include <filesystem>

#include "core/image_resample.h"
#include "geometry/calibration_json.h"
#include "io/frame_files.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/volume_reader.h"

namespace af::scene {

Result<SceneResources> loadSceneResources(const Scene& scene) {
  SceneResources r;
  if (scene.mesh) {
    auto mesh = io::readPly(scene.mesh->file);
    if (!mesh.ok()) return mesh.error();
    if (!mesh->hasNormals()) computeVertexNormals(*mesh);
    r.mesh = std::move(mesh).value();
  }
  if (scene.softTissue) {
    AF_ASSIGN(r.softTissue, io::readVolume(scene.softTissue->file));
  }
  if (!scene.calibrationFile.empty()) {
    AF_ASSIGN(r.calibration, geometry::loadCalibration(scene.calibrationFile));
  }
  if (scene.fluoro) {
    const std::string ext = std::filesystem::path(scene.fluoro->file).extension().string();
    if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".PNG") {
      AF_ASSIGN(Image image, io::readImage(scene.fluoro->file));
      r.stillFrame = luminance(image);  // a colour file contributes its luma
    } else {
      AF_ASSIGN(r.fluoro, io::openFrameSource(scene.fluoro->file, scene.fluoro->framesPerSecond));
    }
  }
  return r;
}

Result<std::unique_ptr<SceneRenderer>> SceneRenderer::create(const vk::Context& ctx, const Scene& scene,
                                                             const SceneResources& resources) {
  auto sr = std::unique_ptr<SceneRenderer>(new SceneRenderer());
  sr->resources_ = &resources;
  AF_ASSIGN(sr->fusion_, render::FusionRenderer::create(ctx, scene.carm.detectorWidthPx, scene.carm.detectorHeightPx));
  if (scene.mesh && resources.mesh) AF_TRY(sr->fusion_->setMesh(&*resources.mesh, scene.mesh->rgb, scene.mesh->ambient));
  if (scene.softTissue && resources.softTissue) {
    render::SoftTissueLayer layer;
    layer.volume = &*resources.softTissue;
    layer.movingFromFixed = scene.softTissue->movingFromFixed;
    layer.transferFunction = scene.softTissue->transferFunction;
    layer.slab = scene.softTissue->slab;
    layer.samplesPerVoxel = scene.softTissue->samplesPerVoxel;
    layer.cullTransparentSlices = scene.softTissue->cullTransparentSlices;
    layer.preintegrated = scene.softTissue->preintegrated;
    AF_TRY(sr->fusion_->setSoftTissue(&layer));
  }
  return sr;
}

Result<render::FusionFrame> SceneRenderer::renderFrame(const Scene& scene, const Image* fluoroFrame) {
  const SceneRevisions& now = scene.revisions();
  const bool first = !last_.has_value();
  if (first || now.carm != last_->carm) {
    const geometry::CalibrationTable* table = resources_->calibration ? &*resources_->calibration : nullptr;
    AF_TRY(geometry::updateCarmGeometry(scene.carm, table, geometry_));
  }
  if (!first && scene.softTissue && (now.slab != last_->slab || now.transferFunction != last_->transferFunction))
    AF_TRY(fusion_->updateSoftTissue(scene.softTissue->slab, scene.softTissue->transferFunction));
  const bool layersDirty = first || now.layersDifferFrom(*last_);
  // A moving C-arm changes the image content: the recursive filter must not smear old frames in.
  const bool resetTemporal = first || now.carm != last_->carm;
  auto frame = fusion_->render(geometry_, fluoroFrame, scene.blend, layersDirty, resetTemporal);
  if (frame.ok()) last_ = now;
  return frame;
}

}  // namespace af::scene

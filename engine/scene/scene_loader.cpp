#include "scene/scene_loader.h"

#include <filesystem>

#include "core/image_resample.h"
#include "geometry/calibration_json.h"
#include "io/frame_files.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/volume_reader.h"
#include "render/volume/volume_renderer.h"

namespace af::scene {

Result<VolumeViewSetup> loadVolumeView(const Scene& scene, const SceneResources& resources) {
  if (!scene.volumeView) return makeError(ErrorCode::InvalidArgument, "the scene has no \"volume_view\"");
  const VolumeView& v = *scene.volumeView;
  VolumeViewSetup out;
  auto volume = io::readVolume(v.file);
  if (!volume.ok()) return volume.error().withContext("volume_view");
  out.volume = std::move(volume).value();
  switch (v.camera) {
    case ViewCamera::Carm: {
      const geometry::CalibrationTable* table = resources.calibration ? &*resources.calibration : nullptr;
      AF_ASSIGN(geometry::CarmGeometry g, geometry::computeCarmGeometry(scene.carm, table));
      out.camera = std::make_unique<geometry::CarmCamera>(g);
      break;
    }
    case ViewCamera::Orbit: {
      geometry::OrbitParams p = v.orbit;
      render::fitOrbitToVolume(out.volume, p, v.orbitCentreGiven);
      AF_ASSIGN(out.camera, geometry::makeOrbitCamera(p));
      break;
    }
    case ViewCamera::Endoscope: {
      AF_ASSIGN(geometry::PinholeCamera c, geometry::PinholeCamera::create(v.endoscope));
      out.camera = std::make_unique<geometry::PinholeCamera>(c);
      break;
    }
  }
  auto resolved = render::resolveRenderSpec(v.render, out.volume);
  if (!resolved.ok()) return resolved.error().withContext("volume_view.render");
  out.render = std::move(resolved).value();
  if (out.render.settings.depthShading > 0.0) render::setDepthRangeFromVolume(out.volume, *out.camera, out.render.settings);
  return out;
}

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
    const std::string& file = scene.fluoro->file;
    const int w = scene.carm.detectorWidthPx, h = scene.carm.detectorHeightPx;
    const std::string ext = std::filesystem::path(file).extension().string();
    if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".PNG") {
      // The frame must be the detector's size: say so from the header, before decoding a file
      // that may claim far more pixels than it holds.
      io::ImageLimits limits;
      limits.maxWidthPx = w, limits.maxHeightPx = h, limits.maxPixels = int64_t(w) * h;
      limits.reason = "the scene's C-arm detector";
      AF_ASSIGN(Image image, io::readImage(file, limits));
      r.stillFrame = luminance(image);  // a colour file contributes its luma
    } else {
      AF_ASSIGN(r.fluoro, io::openFrameSource(file, scene.fluoro->framesPerSecond));
    }
    const int fw = r.stillFrame ? r.stillFrame->width : r.fluoro->width();
    const int fh = r.stillFrame ? r.stillFrame->height : r.fluoro->height();
    if (fw != w || fh != h)
      return makeError(ErrorCode::InvalidFile, "fluoroscopy '" + file + "' is " + std::to_string(fw) + " x " +
                                                   std::to_string(fh) + " px, the scene's C-arm detector " +
                                                   std::to_string(w) + " x " + std::to_string(h) + " px");
  }
  return r;
}

render::SoftTissueLayer softTissueLayerOf(const SoftTissueLayer& s, const Volume& volume) {
  render::SoftTissueLayer layer;
  layer.volume = &volume;
  layer.movingFromFixed = s.movingFromFixed;
  layer.transferFunction = s.transferFunction;
  layer.slab = s.slab;
  layer.samplesPerVoxel = s.samplesPerVoxel;
  layer.cullTransparentSlices = s.cullTransparentSlices;
  layer.preintegrated = s.preintegrated;
  return layer;
}

Result<std::unique_ptr<SceneRenderer>> SceneRenderer::create(const vk::Context& ctx, const Scene& scene,
                                                             const SceneResources& resources) {
  auto sr = std::unique_ptr<SceneRenderer>(new SceneRenderer());
  sr->resources_ = &resources;
  AF_ASSIGN(sr->fusion_, render::FusionRenderer::create(ctx, scene.carm.detectorWidthPx, scene.carm.detectorHeightPx));
  // The renderer's errors do not know the files; the scene does.
  if (scene.mesh && resources.mesh)
    if (Status s = sr->fusion_->setMesh(&*resources.mesh, scene.mesh->rgb, scene.mesh->ambient); !s.ok())
      return s.error().withContext("vessel mesh '" + scene.mesh->file + "'");
  if (scene.softTissue && resources.softTissue) {
    const render::SoftTissueLayer layer = softTissueLayerOf(*scene.softTissue, *resources.softTissue);
    if (Status s = sr->fusion_->setSoftTissue(&layer); !s.ok())
      return s.error().withContext("soft-tissue volume '" + scene.softTissue->file + "'");
  }
  return sr;
}

Result<render::FusionFrame> SceneRenderer::renderFrame(const Scene& scene, const Image* fluoroFrame) {
  // The renderer's own check names neither the file nor the sizes.
  if (fluoroFrame && (fluoroFrame->width != scene.carm.detectorWidthPx ||
                      fluoroFrame->height != scene.carm.detectorHeightPx || fluoroFrame->channels != 1))
    return makeError(ErrorCode::InvalidArgument,
                     "fluoroscopy frame" + (scene.fluoro ? " from '" + scene.fluoro->file + "'" : std::string()) + " is " +
                         std::to_string(fluoroFrame->width) + " x " + std::to_string(fluoroFrame->height) + " px with " +
                         std::to_string(fluoroFrame->channels) + " channel(s); the C-arm detector is " +
                         std::to_string(scene.carm.detectorWidthPx) + " x " + std::to_string(scene.carm.detectorHeightPx) +
                         " px, one channel");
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

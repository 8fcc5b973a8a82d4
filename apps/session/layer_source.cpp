#include "apps/session/layer_source.h"

#include "io/mesh_io.h"
#include "io/volume_reader.h"

namespace af::app {

render::SoftTissueLayer SessionLayers::softTissue(const render::Slab& slab) const {
  render::SoftTissueLayer layer;
  layer.volume = &volume;
  layer.movingFromFixed = movingFromFixed;
  layer.transferFunction = transferFunction;
  layer.slab = slab;
  layer.samplesPerVoxel = samplesPerVoxel;
  layer.cullTransparentSlices = cullTransparentSlices;
  layer.preintegrated = preintegrated;
  return layer;
}

FileLayerSource::FileLayerSource(Paths paths, const SessionLayers& settings)
    : paths_(std::move(paths)) {
  settings_.meshRgb = settings.meshRgb;
  settings_.meshAmbient = settings.meshAmbient;
  settings_.movingFromFixed = settings.movingFromFixed;
  settings_.transferFunction = settings.transferFunction;
  settings_.samplesPerVoxel = settings.samplesPerVoxel;
  settings_.cullTransparentSlices = settings.cullTransparentSlices;
  settings_.preintegrated = settings.preintegrated;
}

namespace {
Result<Mesh> readMeshWithNormals(const std::string& path) {
  AF_ASSIGN(Mesh mesh, io::readPly(path));
  if (mesh.empty()) return makeError(ErrorCode::InvalidFile, "'" + path + "': the vessel mesh has no triangles");
  if (!mesh.hasNormals()) computeVertexNormals(mesh);
  return mesh;
}
}  // namespace

LayerLoad FileLayerSource::load() {
  auto layers = std::make_shared<SessionLayers>(settings_);
  for (auto [path, mesh] : {std::pair{&paths_.mesh, &layers->mesh}, std::pair{&paths_.previewMesh, &layers->previewMesh}}) {
    auto m = readMeshWithNormals(*path);
    if (!m.ok()) return {nullptr, LiveFailure::MeshLoad, "vessel mesh failed to load: " + m.error().message};
    *mesh = std::move(m).value();
  }
  auto v = io::readVolume(paths_.volume);
  if (!v.ok()) return {nullptr, LiveFailure::VolumeLoad, "slab volume failed to load: " + v.error().message};
  layers->volume = std::move(v).value();
  return {std::move(layers), LiveFailure::None, ""};
}

}  // namespace af::app

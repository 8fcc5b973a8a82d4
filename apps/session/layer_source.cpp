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
  return layer;
}

FileLayerSource::FileLayerSource(Paths paths, const SessionLayers& settings)
    : paths_(std::move(paths)),
      movingFromFixed_(settings.movingFromFixed),
      transferFunction_(settings.transferFunction),
      samplesPerVoxel_(settings.samplesPerVoxel) {}

namespace {
Result<Mesh> readMeshWithNormals(const std::string& path) {
  AF_ASSIGN(Mesh mesh, io::readPly(path));
  if (mesh.empty()) return makeError(ErrorCode::InvalidFile, "'" + path + "': the vessel mesh has no triangles");
  if (!mesh.hasNormals()) computeVertexNormals(mesh);
  return mesh;
}
}  // namespace

LayerLoad FileLayerSource::load() {
  auto layers = std::make_shared<SessionLayers>();
  for (auto [path, mesh] : {std::pair{&paths_.mesh, &layers->mesh}, std::pair{&paths_.previewMesh, &layers->previewMesh}}) {
    auto m = readMeshWithNormals(*path);
    if (!m.ok()) return {nullptr, LiveFailure::MeshLoad, "vessel mesh failed to load: " + m.error().message};
    *mesh = std::move(m).value();
  }
  auto v = io::readVolume(paths_.volume);
  if (!v.ok()) return {nullptr, LiveFailure::VolumeLoad, "slab volume failed to load: " + v.error().message};
  layers->volume = std::move(v).value();
  layers->movingFromFixed = movingFromFixed_;
  layers->transferFunction = transferFunction_;
  layers->samplesPerVoxel = samplesPerVoxel_;
  return {std::move(layers), LiveFailure::None, ""};
}

}  // namespace af::app

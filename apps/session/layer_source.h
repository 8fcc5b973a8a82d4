// Where the live session's 3-D layers come from: the vessel mesh (full and preview), the
// registered CT/MR volume with its transfer function, and the registration. The session loads
// them on its rebuild thread, keeps them in memory once loaded (a lost device costs an upload,
// not a reload), and loads them again only when asked to (LiveSession::reloadLayers).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "apps/session/live_state.h"
#include "core/mesh.h"
#include "core/volume.h"
#include "render/fusion_renderer.h"

namespace af::app {

// An empty mesh means no mesh layer, an empty volume no slab layer (a scene may have either
// alone); the live session's layer selection (LiveSession::showLayers) may switch either off.
struct SessionLayers {
  Mesh mesh;         // the vessel mesh of still frames
  Mesh previewMesh;  // the decimated one of moving frames
  std::array<double, 3> meshRgb{0.85, 0.12, 0.1};
  double meshAmbient = 0.3;
  Volume volume;     // CT/MR in its own (moving) world
  Mat4 movingFromFixed{1.0};
  render::TransferFunction transferFunction = render::TransferFunction::ctSoftTissuePreset();
  double samplesPerVoxel = 2.0;  // of still frames (moving frames use the session's preview setting)
  bool cullTransparentSlices = true, preintegrated = false;

  bool hasMesh() const { return !mesh.empty(); }
  bool hasSlab() const { return volume.voxelCount() > 0; }

  // The slab layer at `slab` (the layer's volume points into this object).
  render::SoftTissueLayer softTissue(const render::Slab& slab) const;
};

// The outcome of one load: the layers, or which layer failed and why.
struct LayerLoad {
  std::shared_ptr<const SessionLayers> layers;
  LiveFailure failure = LiveFailure::None;
  std::string message;
};

class LayerSource {
 public:
  virtual ~LayerSource() = default;
  // Called on the session's rebuild thread, never on the frame thread.
  virtual LayerLoad load() = 0;
};

// Layers already in memory (the phantom session of the viewer and the tests).
class MemoryLayerSource : public LayerSource {
 public:
  explicit MemoryLayerSource(std::shared_ptr<const SessionLayers> layers) : layers_(std::move(layers)) {}
  LayerLoad load() override { return {layers_, LiveFailure::None, ""}; }

 private:
  std::shared_ptr<const SessionLayers> layers_;
};

// Layers read from files: two PLY meshes (normals computed when the file has none) and a volume
// in any format io::readVolume reads; the registration and transfer function are given. A read
// or format error is a MeshLoad or VolumeLoad failure whose message names the file.
class FileLayerSource : public LayerSource {
 public:
  struct Paths {
    std::string mesh, previewMesh, volume;
  };
  FileLayerSource(Paths paths, const SessionLayers& settings);  // settings: all but the data
  LayerLoad load() override;

 private:
  Paths paths_;
  SessionLayers settings_;  // everything but the mesh and volume data
};

}  // namespace af::app

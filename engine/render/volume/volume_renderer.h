// VolumeRenderer: GPU volume rendering of a volume for any camera into any render target, every
// mode of render/volume/render_settings.h (DVR with pre-, post- and pre-integrated
// classification, MIP, MinIP, X-ray, CVP, iso-surface) by ray casting with the empty-space grid
// and early termination, and DVR by view-aligned texture slicing (settings.method). The work per
// frame is one dispatch of shaders/volume/raycast.comp or one draw of the slices; what depends
// only on the volume (texture, brick ranges) or on the classification (tables, brick visibility,
// the pre-classified volume, the pre-integration table) is rebuilt only when that changes.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <tuple>

#include "core/image.h"
#include "core/volume.h"
#include "geometry/camera.h"
#include "render/volume/empty_space_grid.h"
#include "render/volume/render_settings.h"
#include "render/volume/render_target.h"
#include "vk/frame_context.h"
#include "vk/kernel.h"
#include "vk/volume_texture.h"

namespace af::render {

struct VolumeRenderStats {
  double gpuMs = 0.0;        // ray-cast dispatch (timestamps)
  double prepareGpuMs = 0.0; // classification rebuilds recorded in this frame (0 when none)
  double totalMs = 0.0;      // CPU wall time: record, submit, wait, read back
  uint64_t samplesTaken = 0, samplesSkipped = 0;  // ray casting
  int slicesDrawn = 0;                              // texture slicing
  bool classificationRebuilt = false;
  bool resultBoundPaused = false;  // adaptiveResultBound paused the bound for this frame
};

struct VolumeFrame {
  Image rgba;  // 4 channels (empty unless read back)
  VolumeRenderStats stats;
};

class VolumeRenderer {
 public:
  static Result<std::unique_ptr<VolumeRenderer>> create(const vk::Context& ctx);
  ~VolumeRenderer();

  // Uploads the volume and builds its brick ranges on the GPU.
  Status setVolume(const Volume& volume);
  const EmptySpaceGrid& grid() const;

  // Renders the camera's view (or a pixel region of it) into the target at the target's size.
  // readBack: copy the pixels to the returned frame (tests, files); otherwise they stay on the
  // GPU for the next pass.
  Result<VolumeFrame> render(const geometry::Camera& camera, const VolumeRenderSettings& settings, RenderTarget& target,
                             bool readBack = true, const geometry::PixelRegion* region = nullptr);
  // Convenience: a target of width x height, rendered and read back.
  Result<VolumeFrame> renderImage(const geometry::Camera& camera, const VolumeRenderSettings& settings, int width,
                                  int height);

 private:
  struct Impl;
  explicit VolumeRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Depth-shading range of a view: from the nearest to the farthest point of the volume's
// bounding sphere along the camera's forward direction, measured from its view point.
void setDepthRangeFromVolume(const Volume& volume, const geometry::Camera& camera, VolumeRenderSettings& settings);

}  // namespace af::render

// FusionRenderer: the fused view of seed 000 section 3.3 in one VkRenderPass with three
// subpasses sharing a colour ("layer") and a depth-stencil attachment, in the detector's pixel
// grid with the C-arm's clipFromWorld:
//   subpass 0  vessel mesh, shaded, writes depth and stencil S1 = 1
//   subpass 1  soft-tissue slab as view-aligned textured slices, back to front, over operator,
//              depth-tested against the mesh, registration applied to the slice geometry,
//              writes S2 = 2 where a sample has alpha > 0
//   subpass 2  the fluoroscopy frame blended per stencil region (input attachment = layer)
// A frame that only brings a new fluoroscopy image reuses the stored layer and depth-stencil
// (a load-op variant of the same pass) and runs only subpass 2.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/fluoro_reference.h"
#include "core/image.h"
#include "core/mesh.h"
#include "core/volume.h"
#include "geometry/carm_geometry.h"
#include "render/slab_slices.h"
#include "render/transfer_function.h"

namespace af::vk {
class Context;
class Image;
}

namespace af::render {

struct SoftTissueLayer {
  const Volume* volume = nullptr;    // CT/MR in its own (moving) world
  Mat4 movingFromFixed{1.0};         // registration result
  TransferFunction transferFunction = TransferFunction::ctSoftTissuePreset();
  Slab slab;
  double samplesPerVoxel = 2.0;      // slice spacing = min voxel spacing / samplesPerVoxel
  bool cullTransparentSlices = true; // skip slices outside bricks visible under the TF
  // Classify each slice's whole segment (front and back samples) from a pre-integrated table
  // instead of one point sample: better quality at the same number of slices.
  bool preintegrated = false;
};

struct FusionTimings {
  double meshMs = 0, slabMs = 0, blendMs = 0, copyMs = 0;  // GPU timestamps; blend includes the fluoroscopy filters
  double gpuTotalMs = 0;
  double cpuTotalMs = 0;  // record + submit + wait + read back
  int slicesDrawn = 0, slicesCulled = 0;
  bool layersRendered = false;  // false: cached layer reused (fluoroscopy-only frame)
};

struct FusionFrame {
  Image rgb;  // 3 channels, [0, 1], detector pixel grid (empty when the renderer does not read back)
  // With setReadBackRgba8: the frame's bytes as rendered (R, G, B, A per pixel, rows top down)
  // instead of rgb, for a caller that hands them to another device (a window) as they are.
  std::vector<uint8_t> rgba8;
  FusionTimings timings;
};

class FusionRenderer {
 public:
  static Result<std::unique_ptr<FusionRenderer>> create(const vk::Context& ctx, int widthPx, int heightPx);
  ~FusionRenderer();

  // Layers; nullptr / empty removes them (their pipelines are never created).
  Status setMesh(const Mesh* mesh, const std::array<double, 3>& rgb = {0.85, 0.12, 0.1}, double ambient = 0.3);
  // True when the current mesh is closed and outward, so its back faces are culled.
  bool meshBackFacesCulled() const;
  Status setSoftTissue(const SoftTissueLayer* layer);
  // Slab or transfer-function changes without re-uploading the volume.
  Status updateSoftTissue(const Slab& slab, const TransferFunction& tf);

  // Renders one frame. layersDirty forces the mesh and slab subpasses (the caller's change
  // tracking says the C-arm, slab or TF moved); otherwise the cached layer is reused. A null
  // frame keeps the previous fluoroscopy image. resetTemporal restarts the recursive filter.
  Result<FusionFrame> render(const geometry::CarmGeometry& geometry, const Image* fluoroFrame,
                             const FluoroBlendSettings& blend, bool layersDirty, bool resetTemporal = false);

  // For tests and the demo: the last frame's layer colour (4 channels, premultiplied), its
  // stencil labels, and the processed fluoroscopy image.
  Result<Image> readLayer();
  Result<std::vector<uint8_t>> readStencil();
  Result<Image> readProcessedFluoro();

  int width() const;
  int height() const;

  // readBack false: frames stay on the GPU in outputImage() (a window blits it to its
  // swapchain); FusionFrame::rgb is then empty. On by default.
  void setReadBack(bool readBack);
  // Read back as RGBA8 bytes (FusionFrame::rgba8) instead of the float image (rgb empty).
  void setReadBackRgba8(bool rgba8);
  // The last frame's RGBA8 image, in TRANSFER_SRC_OPTIMAL after render() (which waits for its
  // frame), ready to be copied or blitted; later frames overwrite it.
  const vk::Image& outputImage() const;

 private:
  struct Impl;
  explicit FusionRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace af::render

// Operations between render targets on the GPU, for zoom rendering and the high-quality region
// (angioscopy/interactive_view.h): enlarge a reduced-resolution target into a full one
// (shaders/volume/upscale.comp: bicubic, Catmull-Rom, clamped to the 2 x 2 nearest source pixels
// against ringing; CPU reference render/reference/reference_upscale.h), and copy one target into
// a rectangle of another. Each call is one submission of its own, ordered after the renderer's
// (the same queue) by a barrier at its start.
#pragma once

#include <memory>

#include "render/volume/render_target.h"
#include "vk/frame_context.h"
#include "vk/kernel.h"

namespace af::render {

class TargetOps {
 public:
  static Result<std::unique_ptr<TargetOps>> create(const vk::Context& ctx);

  // destination <- enlarged source (the two cover the same view); readBack as in VolumeRenderer.
  Result<Image> upscale(RenderTarget& source, RenderTarget& destination, bool readBack);
  // destination's rectangle at (x, y) of source's size <- source; it must fit.
  Result<Image> copyInto(RenderTarget& source, RenderTarget& destination, int x, int y, bool readBack);
  double lastGpuMs() const { return lastMs_; }

 private:
  TargetOps() = default;
  const vk::Context* ctx_ = nullptr;
  vk::FrameContext frame_;
  vk::Kernel upscale_;
  double lastMs_ = 0.0;
};

}  // namespace af::render

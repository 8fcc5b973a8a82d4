// The interactive endoscopic view (seed 002): one volume renderer, three render targets.
//  - Zoom rendering: while the camera moves, the view is rendered into a reduced target and
//    enlarged on the GPU (render/volume/target_ops.h, bicubic) into the full one; when it stops,
//    the full-resolution frame is rendered. The reduction adapts to hold a target frame time:
//    the work is about proportional to the pixel count, so the next scale is
//    scale sqrt(0.9 target / measured) (aiming 10 % under the target), smoothed and kept in
//    [minScale, 1].
//  - The high-quality region (the seed's ray-casting viewing filter): a fine-step, full-quality
//    ray cast of a screen rectangle, rendered into a target of the rectangle's size through the
//    camera's ray grid resampled to it (geometry/camera.h), and copied over the frame.
#pragma once

#include <memory>
#include <optional>

#include "geometry/camera.h"
#include "render/volume/target_ops.h"
#include "render/volume/volume_renderer.h"

namespace af::angioscopy {

// The zoom rendering's target frame rate a user gives (docs/INPUT_RANGES.md; `endoscope
// --target-fps`): 1000 / ZoomPolicy::targetFrameMs.
inline constexpr InputRange kZoomTargetFpsRange{0.1, 1000.0, "frames/s",
                                                "the frame time the zoom aims at, 1 ms to 10 s"};

struct ZoomPolicy {
  double targetFrameMs = 1000.0 / 30.0;  // in [1, 10000]
  double minScale = 0.25;                // in [1/16, 1]
  double smoothing = 0.5;                // weight of the new estimate, in (0, 1]
};
Status validateZoomPolicy(const ZoomPolicy& policy);

class ZoomController {
 public:
  explicit ZoomController(const ZoomPolicy& policy = {}) : policy_(policy) {}
  double scale() const { return scale_; }
  // After a frame rendered at scale() took frameMs.
  void update(double frameMs);
  void reset() { scale_ = 1.0; }

 private:
  ZoomPolicy policy_;
  double scale_ = 1.0;
};

struct ViewFrame {
  Image rgba;                   // full size (empty unless read back)
  double totalMs = 0.0;         // CPU wall time of the frame, render and enlargement
  double scale = 1.0;           // the resolution it was rendered at, relative to the full size
  int renderWidth = 0, renderHeight = 0;
  render::VolumeRenderStats stats;
};

struct ScreenRect {
  int x = 0, y = 0, width = 0, height = 0;  // pixels of the full frame
};

class InteractiveView {
 public:
  static Result<std::unique_ptr<InteractiveView>> create(const vk::Context& ctx, render::VolumeRenderer& renderer,
                                                         int width, int height, const ZoomPolicy& policy = {});

  int width() const { return full_.width(); }
  int height() const { return full_.height(); }
  Status resize(int width, int height);

  // moving: zoom rendering at the controller's scale (scale 1 renders directly); otherwise the
  // full-resolution frame. The camera's native grid is resampled to the target sizes.
  Result<ViewFrame> renderFrame(const geometry::Camera& camera, const render::VolumeRenderSettings& settings,
                                bool moving, bool readBack);
  // A frame at a fixed scale (benchmarks, tests), enlarged when below 1.
  Result<ViewFrame> renderAtScale(const geometry::Camera& camera, const render::VolumeRenderSettings& settings,
                                  double scale, bool readBack);
  // Draws the fine-quality ray cast of rect over the current frame.
  Result<ViewFrame> renderHighQualityRegion(const geometry::Camera& camera, const render::VolumeRenderSettings& fine,
                                            const ScreenRect& rect, bool readBack);

  render::RenderTarget& frame() { return full_; }
  const ZoomController& zoom() const { return zoom_; }
  size_t retiredTargets() const { return retired_.retiredCount(); }  // for tests

 private:
  InteractiveView(const vk::Context& ctx, render::VolumeRenderer& renderer, render::RenderTarget full,
                  std::unique_ptr<render::TargetOps> ops, const ZoomPolicy& policy);
  const vk::Context* ctx_;
  render::VolumeRenderer* renderer_;
  render::RenderTarget full_;
  std::optional<render::RenderTarget> reduced_, region_;
  std::unique_ptr<render::TargetOps> ops_;
  // Holds replaced targets. Nothing is ever submitted through it: the renderer and the target
  // operations wait for their own fences before they return, so a replaced target's last use
  // has run by the next frame, whose start releases it (releaseRetired).
  vk::FrameContext retired_;
  void releaseRetired() { retired_.wait(); }
  ZoomController zoom_;
};

}  // namespace af::angioscopy

// The fused C-arm view from frame to frame: input moves the C-arm (drag, or the panel's angles
// and SID) and the slab (wheel, or the panel); while something moves, frames come from the
// reduced-resolution renderer with the preview mesh; when the motion stops, one full-quality
// frame; otherwise a new fluoroscopy frame is blended over the cached layers whenever the
// stream has one (at its frame rate). Frames stay on the GPU: shown() is the output image of
// the renderer that drew the last one, which the frame composer blits to the window.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "apps/viewer/fused_source.h"
#include "platform/window.h"
#include "render/fusion_renderer.h"

namespace af::app {

struct FusedLayers {
  bool mesh = true, slab = true, fluoro = true;
};

struct ShownImage {
  const vk::Image* image = nullptr;  // TRANSFER_SRC_OPTIMAL, RGBA8
  int width = 0, height = 0;
};

class ViewerSession {
 public:
  static Result<std::unique_ptr<ViewerSession>> create(const vk::Context& ctx, const FusedInputs& inputs, int movingFactor);

  // One iteration at session time `seconds`. Returns the category of the frame it rendered
  // ("moving", "still", "fluoro_only") or "" when nothing changed (the last image stays).
  Result<std::string> step(const platform::InputEvents& input, double seconds);
  ShownImage shown() const;
  bool registrationUnconfirmed() const { return in_.registrationUnconfirmed; }
  bool hasSlab() const { return in_.softTissue.has_value(); }

  // The panels' controls; each setter makes the next step() a moving frame.
  const geometry::CarmPose& pose() const { return pose_; }
  // The fluoroscopy frame on screen (null before the first step).
  const Image* currentFluoro() const {
    return lastFluoroIndex_ < 0 ? nullptr : &in_.fluoroFrames[size_t(lastFluoroIndex_) % in_.fluoroFrames.size()];
  }
  // The soft-tissue volume placed in the C-arm's world by the registration (the motion check
  // compares frames with its DRR); empty without a soft-tissue layer.
  std::optional<Volume> registeredVolume() const;
  void setPose(const geometry::CarmPose& pose);
  const render::Slab& slab() const { return slab_; }
  Status setSlab(const render::Slab& slab);
  const FusedLayers& layers() const { return layers_; }
  Status setLayers(const FusedLayers& layers);
  bool paused() const { return paused_; }

 private:
  ViewerSession(const vk::Context& ctx, const FusedInputs& inputs, int movingFactor)
      : ctx_(&ctx), in_(inputs), movingFactor_(movingFactor), pose_(inputs.pose) {
    if (inputs.softTissue) slab_ = inputs.softTissue->slab;
  }
  Status rebuildRenderers();
  Result<geometry::CarmGeometry> geometryAt(int factor) const;
  FluoroBlendSettings blend() const;

  const vk::Context* ctx_;
  const FusedInputs& in_;
  int movingFactor_;
  std::unique_ptr<render::FusionRenderer> full_, reduced_;
  const render::FusionRenderer* last_ = nullptr;
  geometry::CarmPose pose_;
  render::Slab slab_;
  FusedLayers layers_;
  bool wasMoving_ = false, paused_ = false, first_ = true, changed_ = false;
  int64_t lastFluoroIndex_ = -1;
};

}  // namespace af::app

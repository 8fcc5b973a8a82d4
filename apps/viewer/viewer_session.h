// The fused C-arm view from frame to frame: input moves the C-arm (drag, or the panel's angles
// and SID) and the slab (wheel, or the panel); while something moves, frames are moving frames
// (the reduced-resolution renderer with the preview mesh); when the motion stops, one
// full-quality frame; otherwise a new fluoroscopy frame is blended over the cached layers
// whenever the stream has one (at its frame rate).
//
// The frames come from app::LiveSession (apps/session/live_session.h) on a Vulkan device of its
// own, not the window's: whatever fails in the 3-D layers or that device (a lost device, memory,
// a shader build, a layer load), every frame is still delivered, through the fluoroscopy-only
// path or the CPU, with the status banner drawn in, and the layers come back when the session
// has rebuilt them. Each delivered frame goes into the window through FusedTexture.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "apps/session/live_session.h"
#include "apps/viewer/fused_source.h"
#include "apps/viewer/fused_texture.h"
#include "platform/window.h"

namespace af::app {

struct FusedLayers {
  bool mesh = true, slab = true, fluoro = true;
};

// How the viewer's live session is set up (beyond what the inputs say).
struct FusedSessionOptions {
  int movingFactor = 2;
  bool validation = false;
  RebuildHook rebuildHook;              // testing: the fault injector's (live_faults.h)
  std::unique_ptr<LayerSource> layers;  // null: the inputs' layers, kept in memory
  double startTimeoutMs = 120000.0;     // for the first fused frame
};

class ViewerSession {
 public:
  // The window's device holds the cell's texture; the session creates its own device.
  static Result<std::unique_ptr<ViewerSession>> create(const vk::Context& windowCtx, const FusedInputs& inputs,
                                                       FusedSessionOptions options);

  // One iteration at session time `seconds`. Returns the category of the frame it delivered
  // ("moving", "still", "fluoro_only") or "" when nothing changed (the last image stays).
  // Between composed frames only (FusedTexture::write).
  Result<std::string> step(const platform::InputEvents& input, double seconds);
  ViewBlit blit(const Rect& cell) const { return texture_ ? texture_->blit(cell) : ViewBlit{}; }
  // The window's device failed: the cell's texture goes (before that device), frames go on
  // being delivered and kept (lastFrame()); attachWindow() puts a texture on the new device,
  // holding the last frame, so the next composed frame shows it.
  void detachWindow() { texture_.reset(); }
  void attachWindow(const vk::Context& windowCtx);
  // The last delivered frame as an RGB image (3 channels, [0, 1]; a reduced moving frame at its
  // reduced size); empty before the first.
  Image lastFrame() const;
  // What the last delivered frame showed (state, path, failure, attempt, banner text).
  const LiveStatus& status() const { return status_; }
  LiveSession& live() { return *live_; }
  const LiveSession& live() const { return *live_; }
  // Testing: `f` runs on this thread right before the next frame is delivered (a fault injector
  // arms its fault there, so that it hits that frame's render).
  void beforeNextDelivery(std::function<void(LiveSession&, const LiveInput&)> f) { beforeDelivery_ = std::move(f); }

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
  Status setSlab(const render::Slab& slab);  // an invalid slab is refused
  const FusedLayers& layers() const { return layers_; }
  // Switching the mesh or slab on or off rebuilds the session's layers in the background (live
  // frames with the banner meanwhile); the fluoroscopy switch only changes the blend.
  Status setLayers(const FusedLayers& layers);
  bool paused() const { return paused_; }

 private:
  ViewerSession(const FusedInputs& inputs, int movingFactor);
  void writeTexture();
  LiveInput inputAt(const Image& fluoro, bool moving) const;

  const FusedInputs& in_;
  int movingFactor_;
  std::unique_ptr<FusedTexture> texture_;  // on the window's device; null while it is gone
  std::unique_ptr<LiveSession> live_;
  LiveFrame last_;  // the last delivered frame (status_ is its status)
  LiveStatus status_;
  std::function<void(LiveSession&, const LiveInput&)> beforeDelivery_;
  FluoroBlendSettings blend_;  // the inputs' blend, the fluoroscopy weight off when switched off
  geometry::CarmPose pose_;
  render::Slab slab_;
  FusedLayers layers_;
  bool wasMoving_ = false, paused_ = false, first_ = true, changed_ = false;
  int64_t lastFluoroIndex_ = -1;
};

// The fused inputs' layers as the live session holds them (copies of the mesh and volume), or
// only their settings (colour, registration, transfer function, sampling) without the data.
std::shared_ptr<SessionLayers> sessionLayersOf(const FusedInputs& in, bool withData = true);

}  // namespace af::app

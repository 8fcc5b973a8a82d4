// What the viewer shows from frame to frame: input moves the C-arm (drag) and the slab (wheel);
// while something moves, frames come from the reduced-resolution renderer with the preview
// mesh; when the motion stops, one full-quality frame; otherwise a new fluoroscopy frame is
// blended over the cached layers whenever the simulated stream has one (at its frame rate).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "apps/session/phantom_session.h"
#include "platform/window.h"
#include "render/fusion_renderer.h"

namespace af::app {

class ViewerSession {
 public:
  ViewerSession(PhantomSession& session, render::FusionRenderer& full, render::FusionRenderer& reduced, int movingFactor,
                std::vector<Image> fluoroFrames, double fluoroFps);

  // One iteration at session time `seconds`. Returns the category of the frame it rendered
  // ("moving", "still", "fluoro_only") or "" when nothing changed (the last image stays).
  Result<std::string> step(const platform::InputEvents& input, double seconds);
  // The last rendered frame, RGBA8, width x height of the full renderer.
  const std::vector<uint8_t>& rgba() const { return rgba_; }
  const geometry::CarmPose& pose() const { return pose_; }

 private:
  void keep(const render::FusionFrame& frame);

  PhantomSession& s_;
  render::FusionRenderer& full_;
  render::FusionRenderer& reduced_;
  int movingFactor_;
  std::vector<Image> fluoroFrames_;
  double fluoroFps_;
  FluoroBlendSettings blend_;
  geometry::CarmPose pose_;
  render::Slab slab_;
  bool wasMoving_ = false, paused_ = false, first_ = true;
  int64_t lastFluoroIndex_ = -1;
  std::vector<uint8_t> rgba_;
};

}  // namespace af::app

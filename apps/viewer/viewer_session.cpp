#include "apps/viewer/viewer_session.h"

#include <algorithm>
#include <cmath>

#include "apps/session/frame_helpers.h"
#include "scene/scene.h"

namespace af::app {

ViewerSession::ViewerSession(PhantomSession& session, render::FusionRenderer& full, render::FusionRenderer& reduced,
                             int movingFactor, std::vector<Image> fluoroFrames, double fluoroFps)
    : s_(session), full_(full), reduced_(reduced), movingFactor_(movingFactor), fluoroFrames_(std::move(fluoroFrames)),
      fluoroFps_(fluoroFps), blend_(scene::Scene::defaultBlend()), pose_(session.pose), slab_(session.slab) {
  rgba_.assign(size_t(full.width()) * full.height() * 4, 0);
}

void ViewerSession::keep(const render::FusionFrame& frame) {
  const Image* shown = &frame.rgb;
  Image marked;
  if (s_.registrationUnconfirmed) {  // the fused view marks an unconfirmed registration
    marked = frame.rgb;
    markUnconfirmedRegistration(marked);
    shown = &marked;
  }
  const float* p = shown->pixels.data();
  for (size_t i = 0, n = rgba_.size() / 4; i < n; ++i, p += 3) {
    for (int c = 0; c < 3; ++c) rgba_[i * 4 + c] = uint8_t(std::lround(std::clamp(p[c], 0.0f, 1.0f) * 255.0f));
    rgba_[i * 4 + 3] = 255;
  }
}

Result<std::string> ViewerSession::step(const platform::InputEvents& input, double seconds) {
  if (input.togglePause) paused_ = !paused_;
  bool moved = false;
  if (input.resetView) {
    pose_ = s_.pose;
    slab_ = s_.slab;
    moved = true;
  }
  if (input.dragX != 0.0 || input.dragY != 0.0) {
    // A quarter degree per pixel: primary (LAO/RAO) left-right, secondary (CRA/CAU) up-down.
    pose_.primaryDeg = std::remainder(pose_.primaryDeg + 0.25 * input.dragX, 360.0);
    pose_.secondaryDeg = std::clamp(pose_.secondaryDeg - 0.25 * input.dragY, -89.0, 89.0);
    moved = true;
  }
  if (input.scroll != 0.0) {
    slab_.centerMm += glm::normalize(slab_.normal) * (2.0 * input.scroll);  // 2 mm per wheel step
    for (render::FusionRenderer* r : {&full_, &reduced_}) AF_TRY(r->updateSoftTissue(slab_, s_.transferFunction));
    moved = true;
  }
  const int64_t fluoroIndex = paused_ ? std::max<int64_t>(lastFluoroIndex_, 0) : int64_t(std::floor(seconds * fluoroFps_));
  const bool newFluoro = fluoroIndex != lastFluoroIndex_;
  lastFluoroIndex_ = fluoroIndex;
  const Image& fluoro = fluoroFrames_[size_t(fluoroIndex) % fluoroFrames_.size()];

  if (moved || (input.dragging && wasMoving_)) {
    AF_ASSIGN(render::FusionFrame f, renderReduced(reduced_, pose_, movingFactor_, fluoro, blend_,
                                                   full_.width(), full_.height()));
    keep(f);
    wasMoving_ = true;
    return std::string("moving");
  }
  if (wasMoving_ || first_) {  // the motion ended: one full-quality frame
    AF_ASSIGN(render::FusionFrame f, full_.render(geometryFor(pose_, 1), &fluoro, blend_, true, first_));
    keep(f);
    wasMoving_ = first_ = false;
    return std::string("still");
  }
  if (!newFluoro) return std::string();
  AF_ASSIGN(render::FusionFrame f, full_.render(geometryFor(pose_, 1), &fluoro, blend_, false));
  keep(f);
  return std::string("fluoro_only");
}

}  // namespace af::app

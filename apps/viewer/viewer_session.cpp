#include "apps/viewer/viewer_session.h"

#include <algorithm>
#include <cmath>

#include "core/image_resample.h"
#include "motion/motion_check.h"

namespace af::app {

Result<std::unique_ptr<ViewerSession>> ViewerSession::create(const vk::Context& ctx, const FusedInputs& inputs,
                                                             int movingFactor) {
  std::unique_ptr<ViewerSession> s(new ViewerSession(ctx, inputs, movingFactor));
  AF_TRY(s->rebuildRenderers());
  return s;
}

Status ViewerSession::rebuildRenderers() {
  // A layer switched on or off changes which pipelines the renderers hold: new renderers
  // (each waited for its own last frame, so nothing still uses the old ones).
  AF_ASSIGN(full_, makeFusedRenderer(*ctx_, in_, 1, layers_.mesh, layers_.slab));
  AF_ASSIGN(reduced_, makeFusedRenderer(*ctx_, in_, movingFactor_, layers_.mesh, layers_.slab));
  if (in_.softTissue && layers_.slab)
    for (render::FusionRenderer* r : {full_.get(), reduced_.get()}) AF_TRY(r->updateSoftTissue(slab_, in_.softTissue->transferFunction));
  last_ = nullptr;
  first_ = true;
  return {};
}

void ViewerSession::setPose(const geometry::CarmPose& pose) {
  pose_ = pose;
  changed_ = true;
}

Status ViewerSession::setSlab(const render::Slab& slab) {
  slab_ = slab;
  changed_ = true;
  if (!in_.softTissue || !layers_.slab) return {};
  for (render::FusionRenderer* r : {full_.get(), reduced_.get()}) AF_TRY(r->updateSoftTissue(slab_, in_.softTissue->transferFunction));
  return {};
}

Status ViewerSession::setLayers(const FusedLayers& layers) {
  const bool rebuild = layers.mesh != layers_.mesh || layers.slab != layers_.slab;
  layers_ = layers;
  changed_ = true;
  return rebuild ? rebuildRenderers() : Status{};
}

FluoroBlendSettings ViewerSession::blend() const {
  FluoroBlendSettings b = in_.blend;
  if (!layers_.fluoro)
    for (RegionBlend& r : b.regions) r.fluoroWeight = 0.0;  // the fluoroscopy layer off: the 3-D layers alone
  return b;
}

Result<geometry::CarmGeometry> ViewerSession::geometryAt(int factor) const {
  geometry::CarmPose p = pose_;
  p.detectorWidthPx /= factor;
  p.detectorHeightPx /= factor;
  p.pixelPitchMm *= double(factor);  // the same field of view in fewer pixels
  return geometry::computeCarmGeometry(p, in_.calibration);
}

ShownImage ViewerSession::shown() const {
  if (!last_) return {};
  return {&last_->outputImage(), last_->width(), last_->height()};
}

Result<std::string> ViewerSession::step(const platform::InputEvents& input, double seconds) {
  if (input.togglePause) paused_ = !paused_;
  bool moved = std::exchange(changed_, false);
  if (input.resetView) {
    pose_ = in_.pose;
    if (in_.softTissue) AF_TRY(setSlab(in_.softTissue->slab));
    moved = true;
  }
  if (input.dragX != 0.0 || input.dragY != 0.0) {
    // A quarter degree per pixel: primary (LAO/RAO) left-right, secondary (CRA/CAU) up-down.
    pose_.primaryDeg = std::remainder(pose_.primaryDeg + 0.25 * input.dragX, 360.0);
    pose_.secondaryDeg = std::clamp(pose_.secondaryDeg - 0.25 * input.dragY, -89.0, 89.0);
    moved = true;
  }
  if (input.scroll != 0.0 && in_.softTissue) {
    render::Slab s = slab_;
    s.centerMm += glm::normalize(s.normal) * (2.0 * input.scroll);  // 2 mm per wheel step
    AF_TRY(setSlab(s));
    changed_ = false;
    moved = true;
  }
  const int64_t fluoroIndex = paused_ ? std::max<int64_t>(lastFluoroIndex_, 0) : int64_t(std::floor(seconds * in_.fluoroFps));
  const bool newFluoro = fluoroIndex != lastFluoroIndex_;
  lastFluoroIndex_ = fluoroIndex;
  const Image& fluoro = in_.fluoroFrames[size_t(fluoroIndex) % in_.fluoroFrames.size()];
  const FluoroBlendSettings b = blend();

  if (moved || (input.dragging && wasMoving_)) {
    const Image small = downsampleBox(fluoro, movingFactor_);
    AF_ASSIGN(const geometry::CarmGeometry g, geometryAt(movingFactor_));
    AF_TRY(reduced_->render(g, &small, b, true, true));
    last_ = reduced_.get();
    wasMoving_ = true;
    return std::string("moving");
  }
  AF_ASSIGN(const geometry::CarmGeometry g, geometryAt(1));
  if (wasMoving_ || first_) {  // the motion ended: one full-quality frame
    AF_TRY(full_->render(g, &fluoro, b, true, first_));
    last_ = full_.get();
    wasMoving_ = first_ = false;
    return std::string("still");
  }
  if (!newFluoro) return std::string();
  AF_TRY(full_->render(g, &fluoro, b, false));
  last_ = full_.get();
  return std::string("fluoro_only");
}

std::optional<Volume> ViewerSession::registeredVolume() const {
  if (!in_.softTissue || !in_.softTissue->volume) return std::nullopt;
  return motion::inCarmWorld(*in_.softTissue->volume, in_.softTissue->movingFromFixed);
}

}  // namespace af::app

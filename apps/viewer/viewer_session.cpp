#include "apps/viewer/viewer_session.h"

#include <algorithm>
#include <cmath>

#include "apps/session/frame_helpers.h"
#include "motion/motion_check.h"
#include "render/slab_slices.h"
#include "vk/vk_check.h"

namespace af::app {

namespace {
constexpr double kMovingSamplesPerVoxel = 1.0;  // as the viewer's own renderers used before
}  // namespace

std::shared_ptr<SessionLayers> sessionLayersOf(const FusedInputs& in, bool withData) {
  auto l = std::make_shared<SessionLayers>();
  if (in.mesh && withData) {
    l->mesh = *in.mesh;
    l->previewMesh = in.previewMesh ? *in.previewMesh : *in.mesh;
  }
  l->meshRgb = in.meshRgb;
  l->meshAmbient = in.meshAmbient;
  if (in.softTissue && in.softTissue->volume) {
    const render::SoftTissueLayer& s = *in.softTissue;
    if (withData) l->volume = *s.volume;
    l->movingFromFixed = s.movingFromFixed;
    l->transferFunction = s.transferFunction;
    l->samplesPerVoxel = s.samplesPerVoxel;
    l->cullTransparentSlices = s.cullTransparentSlices;
    l->preintegrated = s.preintegrated;
  }
  return l;
}

ViewerSession::ViewerSession(const FusedInputs& inputs, int movingFactor)
    : in_(inputs),
      movingFactor_(movingFactor),
      blend_(inputs.blend),
      pose_(inputs.pose) {
  if (inputs.softTissue) slab_ = inputs.softTissue->slab;
}

Result<std::unique_ptr<ViewerSession>> ViewerSession::create(const vk::Context& windowCtx, const FusedInputs& inputs,
                                                             FusedSessionOptions o) {
  std::unique_ptr<ViewerSession> s(new ViewerSession(inputs, o.movingFactor));
  s->attachWindow(windowCtx);
  LiveSessionOptions lo;
  lo.width = inputs.pose.detectorWidthPx;
  lo.height = inputs.pose.detectorHeightPx;
  lo.movingFactor = o.movingFactor;
  lo.movingAtReducedSize = true;  // the composer's blit scales them, as it did the viewer's own renderer's
  lo.rgba8Frames = true;          // uploaded as they are (no conversion to floats and back)
  lo.movingSamplesPerVoxel = kMovingSamplesPerVoxel;
  lo.blend = inputs.blend;
  lo.calibration = inputs.calibration;
  lo.context.validation = o.validation;
  lo.registrationUnconfirmed = inputs.registrationUnconfirmed;
  lo.rebuildHook = std::move(o.rebuildHook);
  std::unique_ptr<LayerSource> layers =
      o.layers ? std::move(o.layers) : std::make_unique<MemoryLayerSource>(sessionLayersOf(inputs));
  const LiveInput start = s->inputAt(inputs.fluoroFrames.front(), false);
  s->live_ = std::make_unique<LiveSession>(lo, std::move(layers), start);
  // The first frames show the layers (a --still screenshot is the fused view): wait for them.
  if (!s->live_->waitUntilFull(start, o.startTimeoutMs)) {
    const auto& failures = s->live_->failures();
    return makeError(ErrorCode::DeviceUnavailable, "the fused view's live session did not come up: " +
                                                (failures.empty() ? std::string("timed out") : failures.back().message));
  }
  return s;
}

LiveInput ViewerSession::inputAt(const Image& fluoro, bool moving) const {
  return LiveInput{pose_, slab_, &fluoro, moving, &blend_};
}

void ViewerSession::setPose(const geometry::CarmPose& pose) {
  pose_ = pose;
  changed_ = true;
}

Status ViewerSession::setSlab(const render::Slab& slab) {
  AF_TRY(render::validateSlab(slab));
  slab_ = slab;
  changed_ = true;
  return {};
}

Status ViewerSession::setLayers(const FusedLayers& layers) {
  layers_ = layers;
  changed_ = true;
  blend_ = in_.blend;
  if (!layers_.fluoro)
    for (RegionBlend& r : blend_.regions) r.fluoroWeight = 0.0;  // the fluoroscopy layer off: the 3-D layers alone
  const Image& fluoro = currentFluoro() ? *currentFluoro() : in_.fluoroFrames.front();
  live_->showLayers(layers_.mesh, layers_.slab, inputAt(fluoro, true));
  return {};
}

Result<std::string> ViewerSession::step(const platform::InputEvents& input, double seconds) {
  if (input.togglePause) paused_ = !paused_;
  bool moved = std::exchange(changed_, false);
  if (input.resetView) {
    pose_ = in_.pose;
    if (in_.softTissue) slab_ = in_.softTissue->slab;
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

  std::string category;
  bool moving = false;
  if (moved || (input.dragging && wasMoving_)) {
    category = "moving";
    moving = true;
  } else if (wasMoving_ || first_) {  // the motion ended: one full-quality frame
    category = "still";
  } else if (newFluoro) {
    category = "fluoro_only";
  } else {
    return std::string();
  }
  wasMoving_ = moving;
  first_ = false;
  const LiveInput in = inputAt(fluoro, moving);
  if (beforeDelivery_) std::exchange(beforeDelivery_, nullptr)(*live_, in);
  LiveFrame f = live_->deliver(in);
  // A fault armed for this frame's Vulkan calls that none of them took (the frame came from the
  // CPU path) must not fall on the window's device.
  vk::injectFaultOnThisThreadAfter(0, VK_SUCCESS);
  status_ = f.status;
  last_ = std::move(f);
  writeTexture();
  return category;
}

void ViewerSession::writeTexture() {
  if (!texture_) return;
  if (!last_.rgba8.empty()) texture_->write(last_.rgba8, last_.rgba8Width, last_.rgba8Height);
  else if (!last_.rgb.pixels.empty()) texture_->write(last_.rgb);
}

void ViewerSession::attachWindow(const vk::Context& windowCtx) {
  texture_ = std::make_unique<FusedTexture>(windowCtx, in_.pose.detectorWidthPx, in_.pose.detectorHeightPx);
  writeTexture();
}

Image ViewerSession::lastFrame() const {
  if (!last_.rgba8.empty()) return imageOfRgba8(last_.rgba8, last_.rgba8Width, last_.rgba8Height);
  return last_.rgb;
}

std::optional<Volume> ViewerSession::registeredVolume() const {
  if (!in_.softTissue || !in_.softTissue->volume) return std::nullopt;
  return motion::inCarmWorld(*in_.softTissue->volume, in_.softTissue->movingFromFixed);
}

}  // namespace af::app

#include "apps/viewer/volume_views.h"

#include <algorithm>
#include <cmath>

#include "vk/vk_check.h"

namespace af::app {

namespace {
constexpr int kHistogramBins = 256;
constexpr int64_t kHistogramSamples = 1 << 22;  // a strided sample of larger volumes

std::vector<float> histogramOf(const Volume& v, const ValueRange& range) {
  std::vector<float> bins(kHistogramBins, 0.0f);
  const double span = range.max > range.min ? range.max - range.min : 1.0;
  const int64_t n = v.voxelCount(), stride = std::max<int64_t>(1, n / kHistogramSamples);
  for (int64_t i = 0; i < n; i += stride) {
    const int b = int((v.storedAt(i) * v.rescaleSlope() + v.rescaleIntercept() - range.min) / span * (kHistogramBins - 1));
    bins[size_t(std::clamp(b, 0, kHistogramBins - 1))] += 1.0f;
  }
  return bins;
}
}  // namespace

Result<std::unique_ptr<VolumeViews>> VolumeViews::create(const vk::Context& ctx, const VolumeInputs& in) {
  if (!in.volume) return makeError(ErrorCode::InvalidArgument, "the volume views need a volume (the scene has neither \"volume_view\" nor \"soft_tissue\")");
  std::unique_ptr<VolumeViews> v(new VolumeViews());
  v->ctx_ = &ctx;
  v->volume_ = in.volume;
  AF_ASSIGN(v->renderer_, render::VolumeRenderer::create(ctx));
  AF_TRY(v->renderer_->setVolume(*in.volume));
  v->range_ = in.volume->valueRange();
  v->histogram_ = histogramOf(*in.volume, v->range_);
  try {
    v->retired_ = vk::FrameContext(ctx);
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the volume views failed: ") + e.what());
  }
  if (in.view) {
    v->vr_.spec = in.view->render;
    if (in.view->camera == scene::ViewCamera::Orbit) {
      v->vr_.orbit = in.view->orbit;
      v->vr_.orbitCentreGiven = in.view->orbitCentreGiven;
    }
  }
  render::fitOrbitToVolume(*in.volume, v->vr_.orbit, v->vr_.orbitCentreGiven);
  v->startOrbit_ = v->vr_.orbit;
  auto resolved = render::resolveRenderSpec(v->vr_.spec, *in.volume);
  if (!resolved.ok()) return resolved.error().withContext("volume view of " + in.name);
  v->vr_.resolved = std::move(resolved).value();
  v->mpr_.cursorMm = in.volume->centerWorld();
  v->mpr_.windowLow = v->range_.min;
  v->mpr_.windowHigh = v->range_.max > v->range_.min ? v->range_.max : v->range_.min + 1.0;
  return v;
}

Status VolumeViews::applySpec(const render::RenderSpec& spec, bool presetChanged) {
  AF_ASSIGN(render::ResolvedRender r, render::resolveRenderSpec(spec, *volume_));
  vr_.spec = spec;
  vr_.resolved = std::move(r);
  if (presetChanged) vr_.editedTf.reset();
  vrDirty_ = true;
  return {};
}

void VolumeViews::setEditedTf(const render::TransferFunction& tf) {
  vr_.editedTf = tf;
  vrDirty_ = true;
}

Status VolumeViews::ensureTarget(std::optional<render::RenderTarget>& target, int width, int height, bool& dirty) {
  retired_.wait();  // nothing is submitted through it: this releases what the last frame replaced
  if (!target) {
    AF_ASSIGN(render::RenderTarget t, render::RenderTarget::create(*ctx_, width, height));
    target.emplace(std::move(t));
    dirty = true;
  } else if (target->width() != width || target->height() != height) {
    AF_TRY(target->resize(retired_, width, height));
    dirty = true;
  }
  return {};
}

Result<bool> VolumeViews::renderVolume(const platform::InputEvents& in, int width, int height, bool& moving) {
  if (!vrView_) {
    angioscopy::ZoomPolicy policy;
    policy.targetFrameMs = 1000.0 / 15.0;
    AF_ASSIGN(vrView_, angioscopy::InteractiveView::create(*ctx_, *renderer_, width, height, policy));
    vrDirty_ = true;
  } else if (vrView_->width() != width || vrView_->height() != height) {
    AF_TRY(vrView_->resize(width, height));
    vrDirty_ = true;
  }
  if (in.resetView) vr_.orbit = startOrbit_, vrDirty_ = true;
  moving = false;
  if (in.dragX != 0.0 || in.dragY != 0.0) {  // half a degree per pixel
    vr_.orbit.azimuthDeg = std::remainder(vr_.orbit.azimuthDeg - 0.5 * in.dragX, 360.0);
    vr_.orbit.elevationDeg = std::clamp(vr_.orbit.elevationDeg + 0.5 * in.dragY, -89.0, 89.0);
    moving = true;
  }
  if (in.scroll != 0.0) {  // the wheel zooms: the field of view narrows away from the user
    vr_.orbit.fovDeg = std::clamp(vr_.orbit.fovDeg * std::pow(0.9, in.scroll), 2.0, 120.0);
    moving = true;
  }
  // Render while moving, once at full resolution when the motion stops, and on changes.
  if (!moving && !vrWasMoving_ && !vrDirty_) return false;
  geometry::OrbitParams p = vr_.orbit;
  p.width = width;
  p.height = height;
  AF_ASSIGN(std::unique_ptr<geometry::Camera> camera, geometry::makeOrbitCamera(p));
  render::VolumeRenderSettings s = vr_.resolved.settings;
  if (vr_.editedTf) s.transferFunction = *vr_.editedTf;
  if (s.depthShading > 0.0) render::setDepthRangeFromVolume(*volume_, *camera, s);
  AF_ASSIGN(angioscopy::ViewFrame f, vrView_->renderFrame(*camera, s, moving, false));
  vrGpuMs_ = f.stats.gpuMs;
  vrDirty_ = false;
  vrWasMoving_ = moving;
  return true;
}

Result<bool> VolumeViews::renderMpr(const platform::InputEvents& in, int width, int height) {
  AF_TRY(ensureTarget(mprTarget_, width, height, mprDirty_));
  if (in.resetView) mpr_.cursorMm = volume_->centerWorld(), mprDirty_ = true;
  const bool oblique = mpr_.orientation == render::MprOrientation::Oblique;
  // The plane through the cursor, its pixels fitting the volume's bounding sphere into the cell.
  Vec3 lo, hi;
  volume_->worldBounds(lo, hi);
  const double pixelMm = glm::length(hi - lo) / std::min(width, height);
  auto view = oblique ? render::mprViewCovering(mpr_.cursorMm, mpr_.obliqueNormal, mpr_.obliqueUp, *volume_, pixelMm, width, height)
                      : render::standardMprView(mpr_.orientation, mpr_.cursorMm, *volume_, pixelMm, width, height);
  if (!view.ok()) return view.error();
  if (in.dragX != 0.0 || in.dragY != 0.0 || in.scroll != 0.0) {
    const Vec3 f = glm::normalize(view->normal), r = glm::normalize(glm::cross(f, view->up)), u = glm::cross(r, f);
    mpr_.cursorMm += pixelMm * (in.dragX * r - in.dragY * u);  // the cursor follows the pointer
    mpr_.cursorMm += f * in.scroll * std::min({volume_->spacingMm().x, volume_->spacingMm().y, volume_->spacingMm().z});
    mpr_.cursorMm = glm::clamp(mpr_.cursorMm, lo, hi);
    view->cursorMm = mpr_.cursorMm;
    mprDirty_ = true;
  }
  view->thicknessMm = mpr_.thicknessMm;
  view->slab = mpr_.slab;
  if (!mprDirty_) return false;
  mprView_ = *view;
  AF_ASSIGN(render::MprRenderSetup setup, render::mprRenderSetup(*volume_, mprView_, range_.min));
  setup.settings.windowLow = mpr_.windowLow;
  setup.settings.windowHigh = mpr_.windowHigh > mpr_.windowLow ? mpr_.windowHigh : mpr_.windowLow + 1e-6;
  AF_ASSIGN(render::VolumeFrame f, renderer_->render(*setup.camera, setup.settings, *mprTarget_, false));
  mprGpuMs_ = f.stats.gpuMs;
  mprDirty_ = false;
  return true;
}

}  // namespace af::app

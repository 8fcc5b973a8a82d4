#include "angioscopy/interactive_view.h"

#include "vk/vk_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace af::angioscopy {

Status validateZoomPolicy(const ZoomPolicy& p) {
  if (!(p.targetFrameMs >= 1.0 && p.targetFrameMs <= 1e4))
    return makeError(ErrorCode::InvalidArgument, "zoom rendering's target frame time must be in [1, 10000] ms");
  if (!(p.minScale >= 1.0 / 16.0 && p.minScale <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "zoom rendering's smallest scale must be in [1/16, 1]");
  if (!(p.smoothing > 0.0 && p.smoothing <= 1.0))
    return makeError(ErrorCode::InvalidArgument, "zoom rendering's smoothing must be in (0, 1]");
  return {};
}

void ZoomController::update(double frameMs) {
  if (!(frameMs > 0.0) || !std::isfinite(frameMs)) return;
  // Aim 10 % under the target, so the typical frame meets it rather than straddling it.
  const double estimate = scale_ * std::sqrt(0.9 * policy_.targetFrameMs / frameMs);
  const double next = std::exp((1.0 - policy_.smoothing) * std::log(scale_) + policy_.smoothing * std::log(estimate));
  scale_ = std::clamp(next, policy_.minScale, 1.0);
}

InteractiveView::InteractiveView(const vk::Context& ctx, render::VolumeRenderer& renderer, render::RenderTarget full,
                                 std::unique_ptr<render::TargetOps> ops, const ZoomPolicy& policy)
    : ctx_(&ctx), renderer_(&renderer), full_(std::move(full)), ops_(std::move(ops)), retired_(ctx), zoom_(policy) {}

Result<std::unique_ptr<InteractiveView>> InteractiveView::create(const vk::Context& ctx, render::VolumeRenderer& renderer,
                                                                 int width, int height, const ZoomPolicy& policy) {
  AF_TRY(validateZoomPolicy(policy));
  AF_ASSIGN(render::RenderTarget full, render::RenderTarget::create(ctx, width, height));
  AF_ASSIGN(std::unique_ptr<render::TargetOps> ops, render::TargetOps::create(ctx));
  try {
    return std::unique_ptr<InteractiveView>(new InteractiveView(ctx, renderer, std::move(full), std::move(ops), policy));
  } catch (const vk::VulkanError& e) {
    return makeError(ErrorCode::DeviceLost, std::string("creating the interactive view failed: ") + e.what());
  }
}

Status InteractiveView::resize(int width, int height) {
  releaseRetired();
  return full_.resize(retired_, width, height);
}

Result<ViewFrame> InteractiveView::renderAtScale(const geometry::Camera& camera, const render::VolumeRenderSettings& s,
                                                 double scale, bool readBack) {
  if (!(scale > 0.0 && scale <= 1.0)) return makeError(ErrorCode::InvalidArgument, "zoom scale must be in (0, 1]");
  const auto start = std::chrono::steady_clock::now();
  releaseRetired();
  ViewFrame out;
  const int w = std::max(8, int(std::lround(full_.width() * scale)));
  const int h = std::max(8, int(std::lround(full_.height() * scale)));
  if (w >= full_.width() && h >= full_.height()) {
    AF_ASSIGN(render::VolumeFrame f, renderer_->render(camera, s, full_, readBack));
    out.rgba = std::move(f.rgba);
    out.stats = f.stats;
    out.renderWidth = full_.width();
    out.renderHeight = full_.height();
  } else {
    if (!reduced_) {
      AF_ASSIGN(render::RenderTarget t, render::RenderTarget::create(*ctx_, w, h));
      reduced_.emplace(std::move(t));
    } else if (reduced_->width() != w || reduced_->height() != h) {
      AF_TRY(reduced_->resize(retired_, w, h));
    }
    AF_ASSIGN(render::VolumeFrame f, renderer_->render(camera, s, *reduced_, false));
    out.stats = f.stats;
    AF_ASSIGN(out.rgba, ops_->upscale(*reduced_, full_, readBack));
    out.renderWidth = w;
    out.renderHeight = h;
  }
  out.scale = double(out.renderWidth) / full_.width();
  out.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Result<ViewFrame> InteractiveView::renderFrame(const geometry::Camera& camera, const render::VolumeRenderSettings& s,
                                               bool moving, bool readBack) {
  if (!moving) return renderAtScale(camera, s, 1.0, readBack);
  AF_ASSIGN(ViewFrame f, renderAtScale(camera, s, zoom_.scale(), readBack));
  zoom_.update(f.totalMs);
  return f;
}

Result<ViewFrame> InteractiveView::renderHighQualityRegion(const geometry::Camera& camera,
                                                           const render::VolumeRenderSettings& fine, const ScreenRect& r,
                                                           bool readBack) {
  if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || r.x + r.width > full_.width() ||
      r.y + r.height > full_.height())
    return makeError(ErrorCode::InvalidArgument, "the high-quality region must lie inside the " +
                                                     std::to_string(full_.width()) + " x " +
                                                     std::to_string(full_.height()) + " frame");
  if (fine.method != render::RenderMethod::RayCast)
    return makeError(ErrorCode::InvalidArgument, "the high-quality region is ray cast");
  const auto start = std::chrono::steady_clock::now();
  releaseRetired();
  if (!region_) {
    AF_ASSIGN(render::RenderTarget t, render::RenderTarget::create(*ctx_, r.width, r.height));
    region_.emplace(std::move(t));
  } else if (region_->width() != r.width || region_->height() != r.height) {
    AF_TRY(region_->resize(retired_, r.width, r.height));
  }
  // The frame's pixel rectangle in the camera's native grid.
  const double sx = double(camera.width()) / full_.width(), sy = double(camera.height()) / full_.height();
  const geometry::PixelRegion native{r.x * sx, r.y * sy, r.width * sx, r.height * sy};
  ViewFrame out;
  AF_ASSIGN(render::VolumeFrame f, renderer_->render(camera, fine, *region_, false, &native));
  out.stats = f.stats;
  AF_ASSIGN(out.rgba, ops_->copyInto(*region_, full_, r.x, r.y, readBack));
  out.renderWidth = r.width;
  out.renderHeight = r.height;
  out.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace af::angioscopy

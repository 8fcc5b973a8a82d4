// The angioscopy view: the endoscopic camera of the viewer's volume (angioscopy/
// interactive_view.h: zoom rendering while the camera moves, the full-resolution frame when it
// stops) on the camera physics of angioscopy/camera_physics.h, so the camera slows near walls
// and never enters them. The wheel pushes it forward (or back), a drag turns it, R returns it to
// its start; the panel's thrust pushes it continuously, or it flies along the nearest vessel
// centreline at a speed the panel sets. Two clicks in the view (ruler mode) pick
// two wall points (angioscopy/picking.h) and make a ruler in mm; dragging an end re-picks it along the ray under
// the pointer, so it follows the vessel wall. The camera starts at the
// scene's endoscope pose when it gives one, else inside the lumens under the angioscopy preset:
// among the points at least half as deep in a lumen as the deepest, the one with the longest
// free view (along an axis or a diagonal) down a vessel, looking along it.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "analysis/centreline_graph.h"
#include "angioscopy/camera_physics.h"
#include "angioscopy/fly_through.h"
#include "angioscopy/interactive_view.h"
#include "angioscopy/opacity_field.h"
#include "angioscopy/picking.h"
#include "angioscopy/ruler.h"
#include "platform/window.h"
#include "render/volume/tf_presets.h"

namespace af::app {

struct AngioscopyControls {
  double fovDeg = 60.0;
  double nearMm = 0.1;
  double thrust = 0.0;           // continuous forward force (mm/s^2 on a unit mass)
  double targetFps = 30.0;       // zoom rendering's goal while moving
  double flySpeedMmPerS = 10.0;  // along the centreline (negative: backwards)
  bool zoomRendering = true;
  angioscopy::PickSettings pick;  // rulers
};

class AngioscopyView {
 public:
  // start: the scene's endoscope pose, or nullopt for the automatic start.
  static Result<std::unique_ptr<AngioscopyView>> create(const vk::Context& ctx, const Volume& volume,
                                                        const std::optional<geometry::PinholeParams>& start);

  // Steps the camera physics by dt and renders when the camera moved, the size changed or the
  // motion just stopped; true when a frame was rendered (moving reports zoom rendering).
  Result<bool> render(const platform::InputEvents& input, double dtSeconds, int width, int height, bool& moving);
  const render::RenderTarget* target() const { return view_ ? &view_->frame() : nullptr; }

  AngioscopyControls& controls() { return controls_; }
  Status applyControls();  // after the panel changed the zoom policy
  const angioscopy::CameraState& state() const { return physics_->state(); }
  geometry::PinholeParams cameraParams() const;  // at the current target size
  double lastScale() const { return lastScale_; }
  Status resetPose();
  // The fly-through: the camera rides the centreline segment nearest the eye (the vessel
  // analysis' centrelines, computed at the first start) at controls().flySpeedMmPerS, from the
  // point nearest the eye; it stops at a wall-free pose's end or when a pose is not free.
  Status startFlyThrough();
  void stopFlyThrough() { flying_ = false; }
  bool flying() const { return flying_; }
  double flownMm() const { return fly_ ? std::abs(fly_->position() - flyStartMm_) : 0.0; }

  // Ruler mode: a pixel of the view (its target grid). The second point of a pair makes a ruler.
  Status addRulerPoint(const Vec2& pixel);
  const std::vector<angioscopy::Ruler>& rulers() const { return rulers_; }
  // The ruler end within radiusPx of a pixel (ruler index, end 0 or 1), if any.
  std::optional<std::pair<size_t, int>> rulerEndAt(const Vec2& pixel, double radiusPx) const;
  // Drags a ruler end to a pixel: it is re-picked along that pixel's ray, so it follows the wall
  // (it stays where it was, and the error says so, when that ray hits no wall).
  Status dragRulerEnd(size_t ruler, int end, const Vec2& pixel);
  const std::optional<Vec2>& pendingPoint() const { return pending_; }
  void clearRulers() { rulers_.clear(), pending_.reset(); }
  // Where a world point lies in the view (pixel centres of the target grid); nullopt behind the eye.
  std::optional<Vec2> project(const Vec3& worldMm) const;

 private:
  AngioscopyView() = default;
  const vk::Context* ctx_ = nullptr;
  const Volume* volume_ = nullptr;
  render::TransferPreset preset_;
  render::VolumeRenderSettings settings_;
  std::unique_ptr<angioscopy::OpacityField> field_;
  std::optional<angioscopy::CameraPhysics> physics_;
  angioscopy::CameraState start_;
  std::unique_ptr<render::VolumeRenderer> renderer_;
  std::unique_ptr<angioscopy::InteractiveView> view_;
  AngioscopyControls controls_;
  std::vector<angioscopy::Ruler> rulers_;
  std::optional<analysis::CentrelineGraph> centrelines_;
  std::optional<angioscopy::FlyThrough> fly_;
  bool flying_ = false;
  double flyStartMm_ = 0.0;
  std::optional<Vec2> pending_;
  bool dirty_ = true, wasMoving_ = false;
  double lastScale_ = 1.0;
};

}  // namespace af::app

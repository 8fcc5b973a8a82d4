// The volume rendering and MPR views of the viewer's volume, one volume renderer for both (the
// same renderer the vr and mpr commands drive): each renders into a render target of its cell's
// size that stays on the GPU, only when its camera, settings or size changed.
//  - Volume rendering: the orbit camera about the volume (drag turns it, the wheel zooms), any
//    mode of render/volume/render_spec.h, and a transfer function the panel may edit. While the
//    camera moves, zoom rendering (angioscopy/interactive_view.h: a reduced frame enlarged on the
//    GPU, its size adapting to hold 15 fps); when it stops, the full-resolution frame.
//  - MPR: one plane (axial, coronal, sagittal or oblique) through a cursor in world mm that the
//    planes share (drag moves the cursor in the plane, the wheel along its normal), thin or a
//    thick slab, shown through a window; the pixel size fits the volume into the cell.
// R (InputEvents::resetView) returns the orbit and the cursor to their starts.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "angioscopy/interactive_view.h"
#include "apps/viewer/fused_source.h"
#include "platform/window.h"
#include "render/volume/mpr.h"
#include "render/volume/render_spec.h"
#include "render/volume/volume_renderer.h"

namespace af::app {

struct VrState {
  geometry::OrbitParams orbit;  // width and height follow the view's cell
  bool orbitCentreGiven = false;
  render::RenderSpec spec;
  render::ResolvedRender resolved;            // the spec against the volume (its TF the preset's)
  std::optional<render::TransferFunction> editedTf;  // the panel's edit of it, when any
};

struct MprState {
  render::MprOrientation orientation = render::MprOrientation::Axial;
  Vec3 cursorMm{0.0};
  Vec3 obliqueNormal{0.0, -0.7071, 0.7071}, obliqueUp{0.0, 0.7071, 0.7071};
  double thicknessMm = 0.0;
  ProjectionMode slab = ProjectionMode::Maximum;
  double windowLow = 0.0, windowHigh = 1.0;
};

class VolumeViews {
 public:
  static Result<std::unique_ptr<VolumeViews>> create(const vk::Context& ctx, const VolumeInputs& inputs);

  const Volume& volume() const { return *volume_; }
  // Histogram of the volume's values (256 bins over its range), for the transfer-function editor.
  const std::vector<float>& histogram() const { return histogram_; }
  ValueRange range() const { return range_; }

  VrState& vr() { return vr_; }
  const VrState& vr() const { return vr_; }
  // Re-resolves the spec (a new mode, preset or quality setting); an edited TF is dropped when
  // the preset changed.
  Status applySpec(const render::RenderSpec& spec, bool presetChanged);
  void setEditedTf(const render::TransferFunction& tf);
  void touchVr() { vrDirty_ = true; }
  MprState& mpr() { return mpr_; }
  const MprState& mpr() const { return mpr_; }
  void touchMpr() { mprDirty_ = true; }
  const render::MprView& mprView() const { return mprView_; }

  // Render when something changed (or the cell's size did); true when a frame was rendered.
  Result<bool> renderVolume(const platform::InputEvents& input, int width, int height, bool& moving);
  Result<bool> renderMpr(const platform::InputEvents& input, int width, int height);
  const render::RenderTarget* vrTarget() const { return vrView_ ? &vrView_->frame() : nullptr; }
  const render::RenderTarget* mprTarget() const { return mprTarget_ ? &*mprTarget_ : nullptr; }
  double lastVrGpuMs() const { return vrGpuMs_; }
  double lastMprGpuMs() const { return mprGpuMs_; }

 private:
  VolumeViews() = default;
  Status ensureTarget(std::optional<render::RenderTarget>& target, int width, int height, bool& dirty);

  const vk::Context* ctx_ = nullptr;
  const Volume* volume_ = nullptr;
  std::unique_ptr<render::VolumeRenderer> renderer_;
  std::vector<float> histogram_;
  ValueRange range_;
  VrState vr_;
  geometry::OrbitParams startOrbit_;  // R returns here
  MprState mpr_;
  render::MprView mprView_;
  std::unique_ptr<angioscopy::InteractiveView> vrView_;
  std::optional<render::RenderTarget> mprTarget_;
  vk::FrameContext retired_;  // replaced targets, kept until the next frame (the renderer waits for its own)
  bool vrDirty_ = true, mprDirty_ = true, vrWasMoving_ = false;
  double vrGpuMs_ = 0.0, mprGpuMs_ = 0.0;
};

}  // namespace af::app

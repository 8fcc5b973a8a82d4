// The viewer's panels (Dear ImGui), in one column beside the views: which views are shown; the
// fused view's layers, C-arm angles and SID, and slab (position, orientation, thickness); the
// volume rendering's mode and quality settings and its transfer-function editor over the
// volume's histogram with the presets; the MPR plane, cursor, slab and window; the angioscopy
// camera, zoom rendering and rulers; and the frame timings of every view. Panel changes go
// straight to the views' setters; a refused change is shown in the panel (and on stderr).
#pragma once

#include "apps/session/motion_schedule.h"

#include <deque>
#include <map>
#include <string>

#include "apps/viewer/angioscopy_view.h"
#include "apps/viewer/tf_editor.h"
#include "apps/viewer/view_layout.h"
#include "apps/viewer/viewer_session.h"
#include "apps/viewer/volume_views.h"

namespace af::app {

// Frame times per view and of the composing pass, the last kHistory of each.
struct FrameTimings {
  static constexpr size_t kHistory = 240;
  std::map<std::string, std::deque<float>> ms;
  void add(const std::string& what, double milliseconds);
};

struct PanelState {
  ViewMode mode = ViewMode::Grid;
  bool rulerMode = false;
  std::string message;  // the last refused change
  TfEditorState tfEditor;
  std::vector<render::TransferPoint> tfPoints;  // the volume view's function as edited
  std::string tfPreset = "auto";
};

struct PanelTargets {
  ViewerSession* fused = nullptr;       // null: not available
  VolumeViews* volumes = nullptr;
  AngioscopyView* angioscopy = nullptr;
  const FrameTimings* timings = nullptr;
  std::string source, device;
  const MotionVerdict* motion = nullptr;  // the patient-motion check's last verdict (null: off)
  const LiveStatus* live = nullptr;       // the fused view's last frame: what it shows and why
};

// Builds the panels in the column at x = left (the window's height tall).
void drawPanels(PanelState& state, const PanelTargets& targets, float left, float height);

// The volume view's current function, as the editor starts from (after a preset or mode change).
void loadTfIntoEditor(PanelState& state, const VolumeViews& volumes);

}  // namespace af::app

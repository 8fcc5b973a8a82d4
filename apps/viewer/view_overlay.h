// What the viewer draws over its views (Dear ImGui's background list, under the panels): the
// fused view's mark of an unconfirmed registration (the amber and black striped border of
// markUnconfirmedRegistration, apps/session/frame_helpers.h, pixel for pixel at one detector
// pixel per window pixel), the MPR cursor (ticks at the cell's edges and a ring, so the image
// under it stays visible), the angioscopy rulers with their lengths, and in the grid each
// view's name.
#pragma once

#include <vector>

#include "apps/viewer/angioscopy_view.h"
#include "apps/viewer/view_layout.h"
#include "apps/viewer/volume_views.h"

namespace af::app {

struct OverlayInputs {
  bool grid = false;
  bool registrationUnconfirmed = false;
  const VolumeViews* volumes = nullptr;
  const AngioscopyView* angioscopy = nullptr;
};

void drawViewOverlay(const std::vector<ViewCell>& cells, const OverlayInputs& in);

}  // namespace af::app

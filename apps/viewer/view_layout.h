// Where the views lie in the window: one view over the whole view area, or the four side by
// side in a 2 x 2 grid (fused, volume rendering / MPR, angioscopy); the panels take a column to
// the right of the view area, so no panel ever covers a view.
#pragma once

#include <string>
#include <vector>

#include "core/result.h"

namespace af::app {

enum class ViewKind { Fused, Volume, Mpr, Angioscopy };
inline constexpr ViewKind kAllViews[] = {ViewKind::Fused, ViewKind::Volume, ViewKind::Mpr, ViewKind::Angioscopy};
const char* viewName(ViewKind kind);  // "fused", "volume", "mpr", "angioscopy"

enum class ViewMode { Grid, Fused, Volume, Mpr, Angioscopy };
Result<ViewMode> viewModeFromName(const std::string& name);  // the names above and "grid"
const char* viewModeName(ViewMode mode);

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  bool contains(double px, double py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

struct ViewCell {
  ViewKind kind;
  Rect rect;
};

inline constexpr int kPanelWidthPx = 360;
inline constexpr int kMinWindowHeightPx = 600;  // the panels need the room even beside a small view
// The window's background behind the cells (RGB in [0, 1]): the composer's clear colour, and
// what the CPU draws while the window has no device (window_screen.h).
inline constexpr float kWindowBackgroundRgb[3] = {0.08f, 0.08f, 0.09f};

// The cells of a view area of width x height pixels (at the window's top left).
std::vector<ViewCell> layoutViews(ViewMode mode, int width, int height);

}  // namespace af::app

#include "apps/viewer/view_layout.h"

namespace af::app {

const char* viewName(ViewKind k) {
  switch (k) {
    case ViewKind::Fused: return "fused";
    case ViewKind::Volume: return "volume";
    case ViewKind::Mpr: return "mpr";
    case ViewKind::Angioscopy: return "angioscopy";
  }
  return "?";
}

Result<ViewMode> viewModeFromName(const std::string& n) {
  if (n == "grid") return ViewMode::Grid;
  if (n == "fused") return ViewMode::Fused;
  if (n == "volume") return ViewMode::Volume;
  if (n == "mpr") return ViewMode::Mpr;
  if (n == "angioscopy") return ViewMode::Angioscopy;
  return makeError(ErrorCode::InvalidArgument, "unknown view '" + n + "' (fused, volume, mpr, angioscopy or grid)");
}

const char* viewModeName(ViewMode m) {
  switch (m) {
    case ViewMode::Grid: return "grid";
    case ViewMode::Fused: return "fused";
    case ViewMode::Volume: return "volume";
    case ViewMode::Mpr: return "mpr";
    case ViewMode::Angioscopy: return "angioscopy";
  }
  return "?";
}

std::vector<ViewCell> layoutViews(ViewMode mode, int width, int height) {
  if (mode != ViewMode::Grid) {
    const ViewKind k = mode == ViewMode::Fused    ? ViewKind::Fused
                       : mode == ViewMode::Volume ? ViewKind::Volume
                       : mode == ViewMode::Mpr    ? ViewKind::Mpr
                                                  : ViewKind::Angioscopy;
    return {{k, {0, 0, width, height}}};
  }
  const int w = width / 2, h = height / 2;
  return {{ViewKind::Fused, {0, 0, w, h}},
          {ViewKind::Volume, {w, 0, width - w, h}},
          {ViewKind::Mpr, {0, h, w, height - h}},
          {ViewKind::Angioscopy, {w, h, width - w, height - h}}};
}

}  // namespace af::app

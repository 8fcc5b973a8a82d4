// The transfer-function editor of the volume-rendering panel, drawn over the volume's
// histogram (log counts): each control point is a handle at (value, extinction) filled with its
// colour. Drag a handle to move it (values stay strictly increasing), double-click empty space
// to add a point (colour and extinction interpolated there), right-click a handle to remove it
// (two points stay), and edit the selected point's colour below the plot.
#pragma once

#include <vector>

#include "core/volume.h"
#include "render/transfer_function.h"

namespace af::app {

struct TfEditorState {
  int selected = -1, dragging = -1;
  double tauScale = 1.0;  // extinction at the plot's top, fixed while editing one function
};

// Edits points in place; true when they changed (and still make a valid transfer function).
bool editTransferFunction(TfEditorState& state, std::vector<render::TransferPoint>& points,
                          const std::vector<float>& histogram, const ValueRange& range);
// The scale a freshly loaded function is shown at.
double tauScaleFor(const std::vector<render::TransferPoint>& points);

}  // namespace af::app

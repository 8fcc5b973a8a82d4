// The window as the CPU draws it while the window's Vulkan device is gone (window_device.h):
// the background, the fused view's last delivered frame scaled into its cell (nearest pixel),
// the other cells dark (their views live on the failed device), and where the panels were
// (they need the device) a red banner saying so, so that nothing covers the live image.
#pragma once

#include <string>
#include <vector>

#include "apps/viewer/view_layout.h"
#include "core/image.h"

namespace af::app {

// "WINDOW GPU: DEVICE LOST - 3D VIEWS OFF - RECOVERING (TRY 2)"
std::string windowDownText(const std::string& failureKind, int attempt);

// The window-sized RGB image without the live image: the background and, in the panels'
// column from x = panelX to the right edge, the banner. Drawn when the outage starts and when
// its text changes; each frame then draws only the fused cell over it (fusedCell).
Image windowBackdrop(int width, int height, int panelX, const std::string& bannerText);

// The fused view's frame scaled (nearest pixel) to its cell's size: empty when there is no
// frame yet (or no fused cell). `fused` may be smaller than the cell (a reduced moving frame).
Image fusedCell(const ViewCell& cell, const Image& fused);

}  // namespace af::app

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

// The window-sized RGB image, the panels' column from x = panelX to the right edge; `fused`
// may be empty (nothing delivered yet) or smaller than its cell (a reduced moving frame), and
// is scaled to the cell.
Image windowWithoutDevice(int width, int height, int panelX, const std::vector<ViewCell>& cells, const Image& fused,
                          const std::string& bannerText);

}  // namespace af::app

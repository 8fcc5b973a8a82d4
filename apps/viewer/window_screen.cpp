#include "apps/viewer/window_screen.h"

#include <algorithm>
#include <cctype>

#include "apps/session/status_banner.h"

namespace af::app {

std::string windowDownText(const std::string& failureKind, int attempt) {
  std::string kind = failureKind;
  for (char& c : kind) c = c == '_' ? ' ' : char(std::toupper(static_cast<unsigned char>(c)));
  return "WINDOW GPU: " + kind + " - 3D VIEWS OFF - RECOVERING (TRY " + std::to_string(std::max(attempt, 1)) + ")";
}

Image windowBackdrop(int width, int height, int panelX, const std::string& bannerText) {
  Image out(width, height, 3);
  for (size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] = kWindowBackgroundRgb[i % 3];
  panelX = std::clamp(panelX, 0, width);
  if (panelX < width) {
    Image column(width - panelX, height, 3);
    for (size_t i = 0; i < column.pixels.size(); ++i) column.pixels[i] = kWindowBackgroundRgb[i % 3];
    drawStatusBanner(column, bannerText, kBannerRed);
    for (int y = 0; y < height; ++y)
      for (int x = panelX; x < width; ++x)
        for (int ch = 0; ch < 3; ++ch) out.at(x, y, ch) = column.at(x - panelX, y, ch);
  }
  return out;
}

Image fusedCell(const ViewCell& cell, const Image& fused) {
  if (cell.kind != ViewKind::Fused || fused.channels != 3 || fused.width <= 0 || fused.height <= 0 ||
      cell.rect.width <= 0 || cell.rect.height <= 0)
    return {};
  if (fused.width == cell.rect.width && fused.height == cell.rect.height) return fused;
  Image out(cell.rect.width, cell.rect.height, 3);
  for (int y = 0; y < out.height; ++y) {
    const int sy = std::min(fused.height - 1, y * fused.height / out.height);
    for (int x = 0; x < out.width; ++x) {
      const int sx = std::min(fused.width - 1, x * fused.width / out.width);
      for (int ch = 0; ch < 3; ++ch) out.at(x, y, ch) = fused.at(sx, sy, ch);
    }
  }
  return out;
}

}  // namespace af::app

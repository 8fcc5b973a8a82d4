#include "apps/viewer/view_overlay.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace af::app {

namespace {

// The bands x + y in [a, a + stripe) (pixel indices), amber for even a / stripe, inside the
// border; drawn without anti-aliasing, so a pixel is covered exactly when its centre is.
void drawUnconfirmedStripes(ImDrawList* dl, const Rect& c) {
  const int border = std::max(4, std::min(c.width, c.height) / 40), stripe = 2 * border;
  const ImDrawListFlags flags = dl->Flags;
  dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;
  const Rect strips[4] = {{c.x, c.y, c.width, border},
                          {c.x, c.y + c.height - border, c.width, border},
                          {c.x, c.y + border, border, c.height - 2 * border},
                          {c.x + c.width - border, c.y + border, border, c.height - 2 * border}};
  for (const Rect& s : strips) {
    dl->PushClipRect(ImVec2(float(s.x), float(s.y)), ImVec2(float(s.x + s.width), float(s.y + s.height)), false);
    const float y0 = float(s.y - c.y), y1 = float(s.y - c.y + s.height);
    for (int k = 0; k * stripe <= c.width + c.height; ++k) {
      // Pixel (x, y) has its centre at X + Y = x + y + 1: the edges half a pixel off the
      // centres keep every centre off an edge, so x + y in [k stripe, (k + 1) stripe) is covered.
      const float a = float(k * stripe) + 0.5f, b = a + float(stripe);
      const ImVec2 q[4] = {ImVec2(c.x + a - y0, c.y + y0), ImVec2(c.x + b - y0, c.y + y0), ImVec2(c.x + b - y1, c.y + y1),
                           ImVec2(c.x + a - y1, c.y + y1)};
      dl->AddConvexPolyFilled(q, 4, k % 2 == 0 ? IM_COL32(255, 179, 0, 255) : IM_COL32(0, 0, 0, 255));
    }
    dl->PopClipRect();
  }
  dl->Flags = flags;
}

void drawMprCursor(ImDrawList* dl, const Rect& c, const VolumeViews& v) {
  const render::MprView& view = v.mprView();
  if (view.width <= 0) return;
  const Vec2 px = render::mprPixelOf(view, view.cursorMm);
  const float x = float(c.x + (px.x + 0.5) * c.width / view.width), y = float(c.y + (px.y + 0.5) * c.height / view.height);
  const ImU32 colour = IM_COL32(120, 230, 80, 255);
  const float tick = 10.0f;
  dl->AddLine(ImVec2(x, float(c.y)), ImVec2(x, float(c.y) + tick), colour);
  dl->AddLine(ImVec2(x, float(c.y + c.height) - tick), ImVec2(x, float(c.y + c.height)), colour);
  dl->AddLine(ImVec2(float(c.x), y), ImVec2(float(c.x) + tick, y), colour);
  dl->AddLine(ImVec2(float(c.x + c.width) - tick, y), ImVec2(float(c.x + c.width), y), colour);
  dl->AddCircle(ImVec2(x, y), 4.0f, colour);
}

void drawRulers(ImDrawList* dl, const Rect& c, const AngioscopyView& a) {
  const ImU32 colour = IM_COL32(0, 230, 255, 255);
  auto toWindow = [&](const Vec2& p) { return ImVec2(float(c.x + p.x + 0.5), float(c.y + p.y + 0.5)); };
  dl->PushClipRect(ImVec2(float(c.x), float(c.y)), ImVec2(float(c.x + c.width), float(c.y + c.height)), true);
  for (const angioscopy::Ruler& r : a.rulers()) {
    const auto p0 = a.project(r.end(0).pick.pointMm), p1 = a.project(r.end(1).pick.pointMm);
    if (!p0 || !p1) continue;
    const ImVec2 w0 = toWindow(*p0), w1 = toWindow(*p1);
    dl->AddLine(w0, w1, colour, 2.0f);
    dl->AddCircleFilled(w0, 3.0f, colour);
    dl->AddCircleFilled(w1, 3.0f, colour);
    char label[32];
    std::snprintf(label, sizeof label, "%.2f mm", r.lengthMm());
    dl->AddText(ImVec2(0.5f * (w0.x + w1.x) + 4.0f, 0.5f * (w0.y + w1.y) - 16.0f), colour, label);
  }
  if (a.pendingPoint()) dl->AddCircle(toWindow(*a.pendingPoint()), 5.0f, colour, 0, 2.0f);
  dl->PopClipRect();
}

}  // namespace

void drawViewOverlay(const std::vector<ViewCell>& cells, const OverlayInputs& in) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (const ViewCell& cell : cells) {
    if (cell.kind == ViewKind::Fused && in.registrationUnconfirmed) drawUnconfirmedStripes(dl, cell.rect);
    if (cell.kind == ViewKind::Mpr && in.volumes) drawMprCursor(dl, cell.rect, *in.volumes);
    if (cell.kind == ViewKind::Angioscopy && in.angioscopy) drawRulers(dl, cell.rect, *in.angioscopy);
    if (in.grid) {
      dl->AddRect(ImVec2(float(cell.rect.x), float(cell.rect.y)),
                  ImVec2(float(cell.rect.x + cell.rect.width), float(cell.rect.y + cell.rect.height)), IM_COL32(60, 60, 70, 255));
      dl->AddText(ImVec2(float(cell.rect.x + 6), float(cell.rect.y + 4)), IM_COL32(255, 255, 255, 200), viewName(cell.kind));
    }
  }
}

}  // namespace af::app

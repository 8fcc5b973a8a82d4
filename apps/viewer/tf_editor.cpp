#include "apps/viewer/tf_editor.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace af::app {

namespace {
ImU32 colourOf(const render::TransferPoint& p, int alpha = 255) {
  return IM_COL32(int(p.rgb[0] * 255.0), int(p.rgb[1] * 255.0), int(p.rgb[2] * 255.0), alpha);
}
}  // namespace

double tauScaleFor(const std::vector<render::TransferPoint>& points) {
  double m = 0.0;
  for (const render::TransferPoint& p : points) m = std::max(m, p.extinctionPerMm);
  return std::max(1e-3, 1.25 * m);
}

bool editTransferFunction(TfEditorState& st, std::vector<render::TransferPoint>& points, const std::vector<float>& histogram,
                          const ValueRange& range) {
  const ImVec2 size(ImGui::GetContentRegionAvail().x, 140.0f);
  const ImVec2 p0 = ImGui::GetCursorScreenPos(), p1(p0.x + size.x, p0.y + size.y);
  ImGui::InvisibleButton("tf_canvas", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(25, 25, 28, 255));
  // The plot spans the volume's range and whatever the points reach beyond it.
  const double lo = std::min(range.min, points.front().value), hi = std::max(range.max, points.back().value);
  const double span = hi > lo ? hi - lo : 1.0;
  auto xOf = [&](double v) { return p0.x + float((v - lo) / span) * size.x; };
  auto yOf = [&](double tau) { return p1.y - float(std::clamp(tau / st.tauScale, 0.0, 1.0)) * size.y; };
  auto valueAt = [&](float x) { return lo + double(x - p0.x) / size.x * span; };
  auto tauAt = [&](float y) { return std::max(0.0, double(p1.y - y) / size.y * st.tauScale); };

  float peak = 0.0f;
  for (float c : histogram) peak = std::max(peak, std::log1p(c));
  const size_t bins = histogram.size();
  for (size_t i = 0; i < bins && peak > 0.0f; ++i) {
    const double v0 = range.min + (range.max - range.min) * double(i) / double(bins);
    const double v1 = range.min + (range.max - range.min) * double(i + 1) / double(bins);
    const float h = std::log1p(histogram[i]) / peak * size.y;
    dl->AddRectFilled(ImVec2(xOf(v0), p1.y - h), ImVec2(std::max(xOf(v1), xOf(v0) + 1.0f), p1.y), IM_COL32(90, 90, 100, 255));
  }
  for (size_t i = 0; i + 1 < points.size(); ++i)
    dl->AddLine(ImVec2(xOf(points[i].value), yOf(points[i].extinctionPerMm)),
                ImVec2(xOf(points[i + 1].value), yOf(points[i + 1].extinctionPerMm)), IM_COL32(230, 230, 230, 255), 2.0f);

  const ImGuiIO& io = ImGui::GetIO();
  const bool hovered = ImGui::IsItemHovered();
  int nearest = -1;
  float nearestDistance = 8.0f;  // pixels
  for (size_t i = 0; i < points.size(); ++i) {
    const float dx = io.MousePos.x - xOf(points[i].value), dy = io.MousePos.y - yOf(points[i].extinctionPerMm);
    if (const float d = std::sqrt(dx * dx + dy * dy); d < nearestDistance) nearestDistance = d, nearest = int(i);
  }
  bool changed = false;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) st.dragging = st.selected = nearest;
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) st.dragging = -1;
  if (st.dragging >= 0 && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
    const size_t i = size_t(st.dragging);
    const double gap = 1e-6 * span;  // values stay strictly increasing
    double v = valueAt(io.MousePos.x);
    if (i > 0) v = std::max(v, points[i - 1].value + gap);
    if (i + 1 < points.size()) v = std::min(v, points[i + 1].value - gap);
    points[i].value = v;
    points[i].extinctionPerMm = std::min(100.0, tauAt(io.MousePos.y));
    changed = true;
  }
  if (hovered && nearest < 0 && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    const double v = valueAt(io.MousePos.x);
    const auto at = std::upper_bound(points.begin(), points.end(), v,
                                     [](double value, const render::TransferPoint& p) { return value < p.value; });
    render::TransferPoint p;
    p.value = v;
    p.extinctionPerMm = tauAt(io.MousePos.y);
    const render::TransferPoint& near = at == points.end() ? points.back() : *at;
    p.rgb = near.rgb;
    st.selected = int(points.insert(at, p) - points.begin());
    changed = true;
  }
  if (hovered && nearest >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && points.size() > 2) {
    points.erase(points.begin() + nearest);
    st.selected = st.dragging = -1;
    changed = true;
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const ImVec2 c(xOf(points[i].value), yOf(points[i].extinctionPerMm));
    dl->AddCircleFilled(c, 5.0f, colourOf(points[i]));
    dl->AddCircle(c, 5.0f, int(i) == st.selected ? IM_COL32(255, 220, 0, 255) : IM_COL32(255, 255, 255, 255), 0, 1.5f);
  }
  if (st.selected >= 0 && st.selected < int(points.size())) {
    render::TransferPoint& p = points[size_t(st.selected)];
    float rgb[3] = {float(p.rgb[0]), float(p.rgb[1]), float(p.rgb[2])};
    if (ImGui::ColorEdit3("point colour", rgb)) {
      for (int c = 0; c < 3; ++c) p.rgb[size_t(c)] = std::clamp(double(rgb[c]), 0.0, 1.0);
      changed = true;
    }
    ImGui::Text("value %.1f   extinction %.3f /mm", p.value, p.extinctionPerMm);
  }
  ImGui::TextDisabled("drag a point; double-click adds, right-click removes");
  return changed;
}

}  // namespace af::app

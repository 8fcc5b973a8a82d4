#include "render/transfer_widgets.h"

#include <algorithm>
#include <cmath>

#include "geometry/json_util.h"

namespace af::render {

namespace ju = geometry::json_util;

namespace {

double ramp(double x, double a, double b, double r) {
  if (!(x >= a && x <= b)) return 0.0;
  return r > 0.0 ? std::clamp(std::min(x - a, b - x) / r, 0.0, 1.0) : 1.0;
}

Status checkWidget(const TransferWidget& w, const std::string& where) {
  auto bad = [&](const std::string& m) { return makeError(ErrorCode::InvalidArgument, where + ": " + m); };
  const double numbers[] = {w.valueLow, w.valueHigh, w.valueCentre, w.halfWidth, w.gradientLow, w.gradientHigh,
                            w.valueRamp, w.gradientRamp, w.extinctionPerMm};
  for (double x : numbers)
    if (!std::isfinite(x)) return bad("every number must be finite");
  if (!(w.gradientLow >= 0.0 && w.gradientHigh > w.gradientLow))
    return bad("the gradient range must satisfy 0 <= low < high (per mm)");
  if (w.kind == WidgetKind::Box) {
    if (!(w.valueHigh > w.valueLow)) return bad("the value range must satisfy low < high");
    if (!(w.valueRamp >= 0.0 && w.valueRamp <= 0.5 * (w.valueHigh - w.valueLow)))
      return bad("value_ramp must be in [0, half the value range]");
    if (!(w.gradientRamp >= 0.0 && w.gradientRamp <= 0.5 * (w.gradientHigh - w.gradientLow)))
      return bad("gradient_ramp must be in [0, half the gradient range]");
  } else if (!(w.halfWidth > 0.0)) {
    return bad("half_width must be positive");
  }
  for (double c : w.rgb)
    if (!(c >= 0.0 && c <= 1.0)) return bad("colour must be in [0, 1]");
  if (!(w.extinctionPerMm >= 0.0 && w.extinctionPerMm <= 100.0)) return bad("extinction must be in [0, 100] per mm");
  return {};
}

Result<std::array<double, 2>> getPair(const nlohmann::json& o, const char* key, const std::string& where) {
  std::array<double, 2> out{};
  AF_TRY(ju::getNumbers(o, key, out.data(), 2, where));
  return out;
}

Result<TransferWidget> widgetFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return ju::fileError(where + " must be an object");
  if (!j.contains("kind") || !j["kind"].is_string()) return ju::fileError(where + ": needs \"kind\": \"box\" or \"triangle\"");
  const std::string kind = j["kind"].get<std::string>();
  TransferWidget w;
  if (kind == "box") {
    AF_TRY(ju::checkKeys(j, {"kind", "value", "gradient_per_mm", "value_ramp", "gradient_ramp", "rgb", "extinction_per_mm"},
                         where));
    AF_ASSIGN(const auto v, getPair(j, "value", where));
    w.valueLow = v[0];
    w.valueHigh = v[1];
    if (j.contains("value_ramp")) {
      AF_ASSIGN(w.valueRamp, ju::getNumber(j, "value_ramp", where));
    }
    if (j.contains("gradient_ramp")) {
      AF_ASSIGN(w.gradientRamp, ju::getNumber(j, "gradient_ramp", where));
    }
  } else if (kind == "triangle") {
    w.kind = WidgetKind::Triangle;
    AF_TRY(ju::checkKeys(j, {"kind", "value", "half_width", "gradient_per_mm", "rgb", "extinction_per_mm"}, where));
    AF_ASSIGN(w.valueCentre, ju::getNumber(j, "value", where));
    AF_ASSIGN(w.halfWidth, ju::getNumber(j, "half_width", where));
  } else {
    return ju::fileError(where + ": kind '" + kind + "' is not box or triangle");
  }
  AF_ASSIGN(const auto g, getPair(j, "gradient_per_mm", where));
  w.gradientLow = g[0];
  w.gradientHigh = g[1];
  AF_TRY(ju::getNumbers(j, "rgb", w.rgb.data(), 3, where));
  AF_ASSIGN(w.extinctionPerMm, ju::getNumber(j, "extinction_per_mm", where));
  return w;
}

}  // namespace

TransferWidget TransferWidget::box(double valueLow, double valueHigh, double gradientLow, double gradientHigh,
                                   double valueRamp, double gradientRamp, const std::array<double, 3>& rgb,
                                   double extinctionPerMm) {
  TransferWidget w;
  w.kind = WidgetKind::Box;
  w.valueLow = valueLow;
  w.valueHigh = valueHigh;
  w.gradientLow = gradientLow;
  w.gradientHigh = gradientHigh;
  w.valueRamp = valueRamp;
  w.gradientRamp = gradientRamp;
  w.rgb = rgb;
  w.extinctionPerMm = extinctionPerMm;
  return w;
}

TransferWidget TransferWidget::triangle(double valueCentre, double halfWidth, double gradientLow, double gradientHigh,
                                        const std::array<double, 3>& rgb, double extinctionPerMm) {
  TransferWidget w;
  w.kind = WidgetKind::Triangle;
  w.valueCentre = valueCentre;
  w.halfWidth = halfWidth;
  w.gradientLow = gradientLow;
  w.gradientHigh = gradientHigh;
  w.rgb = rgb;
  w.extinctionPerMm = extinctionPerMm;
  return w;
}

double TransferWidget::extinction(double v, double g) const {
  if (kind == WidgetKind::Box) return extinctionPerMm * ramp(v, valueLow, valueHigh, valueRamp) * ramp(g, gradientLow, gradientHigh, gradientRamp);
  if (!(g >= gradientLow && g <= gradientHigh)) return 0.0;
  const double width = halfWidth * g / gradientHigh;
  if (!(width > 0.0)) return 0.0;
  return extinctionPerMm * std::max(0.0, 1.0 - std::abs(v - valueCentre) / width);
}

Result<TransferWidgets> TransferWidgets::create(std::vector<TransferWidget> widgets) {
  if (widgets.size() > size_t(kMaxWidgets))
    return makeError(ErrorCode::InvalidArgument, "at most " + std::to_string(kMaxWidgets) + " transfer-function widgets");
  TransferWidgets out;
  if (widgets.empty()) return out;
  out.valueMin_ = 1e300;
  out.valueMax_ = -1e300;
  out.gradientMax_ = 0.0;
  for (size_t i = 0; i < widgets.size(); ++i) {
    AF_TRY(checkWidget(widgets[i], "transfer-function widget " + std::to_string(i)));
    out.valueMin_ = std::min(out.valueMin_, widgets[i].supportLow());
    out.valueMax_ = std::max(out.valueMax_, widgets[i].supportHigh());
    out.gradientMax_ = std::max(out.gradientMax_, widgets[i].gradientHigh);
  }
  out.widgets_ = std::move(widgets);
  return out;
}

Result<TransferWidgets> TransferWidgets::fromJson(const nlohmann::json& json, const std::string& what) {
  if (!json.is_array()) return ju::fileError(what + ": \"widgets\" must be an array");
  std::vector<TransferWidget> widgets;
  for (size_t i = 0; i < json.size(); ++i) {
    AF_ASSIGN(TransferWidget w, widgetFromJson(json[i], what + ": widget " + std::to_string(i)));
    widgets.push_back(w);
  }
  auto r = create(std::move(widgets));
  if (!r.ok()) return ju::fileError(what + ": " + r.error().message);
  return r;
}

nlohmann::json TransferWidgets::toJson() const {
  nlohmann::json out = nlohmann::json::array();
  for (const TransferWidget& w : widgets_) {
    nlohmann::json j;
    if (w.kind == WidgetKind::Box) {
      j = {{"kind", "box"}, {"value", {w.valueLow, w.valueHigh}}, {"value_ramp", w.valueRamp}, {"gradient_ramp", w.gradientRamp}};
    } else {
      j = {{"kind", "triangle"}, {"value", w.valueCentre}, {"half_width", w.halfWidth}};
    }
    j["gradient_per_mm"] = {w.gradientLow, w.gradientHigh};
    j["rgb"] = {w.rgb[0], w.rgb[1], w.rgb[2]};
    j["extinction_per_mm"] = w.extinctionPerMm;
    out.push_back(std::move(j));
  }
  return out;
}

std::array<double, 4> TransferWidgets::evaluate(double value, double gradientPerMm) const {
  std::array<double, 4> out{0.0, 0.0, 0.0, 0.0};
  for (const TransferWidget& w : widgets_) {
    const double tau = w.extinction(value, gradientPerMm);
    if (!(tau > 0.0)) continue;
    for (size_t c = 0; c < 3; ++c) out[c] += tau * w.rgb[c];
    out[3] += tau;
  }
  return out;
}

std::vector<float> TransferWidgets::table() const {
  std::vector<float> t(size_t(kTableValues) * kTableGradients * 4, 0.0f);
  if (empty()) return t;
  for (int j = 0; j < kTableGradients; ++j) {
    const double g = gradientMax_ * double(j) / double(kTableGradients - 1);
    for (int i = 0; i < kTableValues; ++i) {
      const double v = valueMin_ + (valueMax_ - valueMin_) * double(i) / double(kTableValues - 1);
      const std::array<double, 4> e = evaluate(v, g);
      for (size_t c = 0; c < 4; ++c) t[(size_t(j) * kTableValues + size_t(i)) * 4 + c] = float(e[c]);
    }
  }
  return t;
}

std::array<double, 4> TransferWidgets::interpolateTable(const std::vector<float>& t, double value, double g) const {
  std::array<double, 4> out{0.0, 0.0, 0.0, 0.0};
  if (empty()) return out;
  const double u = (value - valueMin_) / (valueMax_ - valueMin_), w = g / gradientMax_;
  if (!(u >= 0.0 && u <= 1.0 && w >= 0.0 && w <= 1.0)) return out;
  const double x = u * (kTableValues - 1), y = w * (kTableGradients - 1);
  const int i0 = std::min(int(x), kTableValues - 1), j0 = std::min(int(y), kTableGradients - 1);
  const int i1 = std::min(i0 + 1, kTableValues - 1), j1 = std::min(j0 + 1, kTableGradients - 1);
  const double fx = x - i0, fy = y - j0;
  auto at = [&](int i, int j, size_t c) { return double(t[(size_t(j) * kTableValues + size_t(i)) * 4 + c]); };
  for (size_t c = 0; c < 4; ++c)
    out[c] = (1 - fy) * ((1 - fx) * at(i0, j0, c) + fx * at(i1, j0, c)) + fy * ((1 - fx) * at(i0, j1, c) + fx * at(i1, j1, c));
  return out;
}

}  // namespace af::render

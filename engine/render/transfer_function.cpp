#include "render/transfer_function.h"

#include <algorithm>
#include <cmath>

#include "geometry/json_util.h"

namespace af::render {

Result<TransferFunction> TransferFunction::create(std::vector<TransferPoint> points) {
  if (points.size() < 2) return makeError(ErrorCode::InvalidArgument, "transfer function needs at least 2 points");
  for (size_t i = 0; i < points.size(); ++i) {
    const TransferPoint& p = points[i];
    const std::string where = "transfer function point " + std::to_string(i);
    if (!std::isfinite(p.value)) return makeError(ErrorCode::InvalidArgument, where + ": value is not finite");
    if (i > 0 && !(p.value > points[i - 1].value))
      return makeError(ErrorCode::InvalidArgument, where + ": values must increase strictly");
    for (double c : p.rgb)
      if (!(c >= 0.0 && c <= 1.0)) return makeError(ErrorCode::InvalidArgument, where + ": colour must be in [0, 1]");
    if (!(p.extinctionPerMm >= 0.0 && p.extinctionPerMm <= 100.0))
      return makeError(ErrorCode::InvalidArgument, where + ": extinction must be in [0, 100] per mm");
  }
  TransferFunction tf;
  tf.points_ = std::move(points);
  tf.table_.resize(size_t(kTableSize) * 4);
  size_t seg = 0;
  for (int i = 0; i < kTableSize; ++i) {
    const double v = tf.valueMin() + (tf.valueMax() - tf.valueMin()) * double(i) / double(kTableSize - 1);
    while (seg + 2 < tf.points_.size() && v > tf.points_[seg + 1].value) ++seg;
    const TransferPoint& a = tf.points_[seg];
    const TransferPoint& b = tf.points_[seg + 1];
    const double f = std::clamp((v - a.value) / (b.value - a.value), 0.0, 1.0);
    for (int c = 0; c < 3; ++c) tf.table_[size_t(i) * 4 + c] = float(a.rgb[c] + f * (b.rgb[c] - a.rgb[c]));
    tf.table_[size_t(i) * 4 + 3] = float(a.extinctionPerMm + f * (b.extinctionPerMm - a.extinctionPerMm));
  }
  return tf;
}

Result<TransferFunction> TransferFunction::fromJson(const nlohmann::json& json) {
  if (!json.is_array()) return makeError(ErrorCode::InvalidFile, "transfer function must be an array of points");
  std::vector<TransferPoint> points;
  for (size_t i = 0; i < json.size(); ++i) {
    const auto& p = json[i];
    const std::string where = "transfer function point " + std::to_string(i);
    if (!p.is_object() || !p.contains("value") || !p["value"].is_number())
      return makeError(ErrorCode::InvalidFile, where + ": needs a numeric \"value\"");
    // scene.h promises that unknown keys are errors: a misspelt "opacity" must not fall back to 0.
    AF_TRY(geometry::json_util::checkKeys(p, {"value", "rgb", "extinction_per_mm"}, where));
    TransferPoint tp;
    tp.value = p["value"].get<double>();
    if (p.contains("rgb")) {
      if (!p["rgb"].is_array() || p["rgb"].size() != 3)
        return makeError(ErrorCode::InvalidFile, where + ": \"rgb\" must hold 3 numbers");
      for (int c = 0; c < 3; ++c) {
        if (!p["rgb"][c].is_number()) return makeError(ErrorCode::InvalidFile, where + ": \"rgb\" must hold numbers");
        tp.rgb[size_t(c)] = p["rgb"][c].get<double>();
      }
    }
    if (p.contains("extinction_per_mm")) {
      if (!p["extinction_per_mm"].is_number())
        return makeError(ErrorCode::InvalidFile, where + ": \"extinction_per_mm\" must be a number");
      tp.extinctionPerMm = p["extinction_per_mm"].get<double>();
    }
    points.push_back(tp);
  }
  auto tf = create(std::move(points));
  if (!tf.ok()) return makeError(ErrorCode::InvalidFile, tf.error().message);
  return tf;
}

nlohmann::json TransferFunction::toJson() const {
  nlohmann::json j = nlohmann::json::array();
  for (const TransferPoint& p : points_)
    j.push_back({{"value", p.value}, {"rgb", {p.rgb[0], p.rgb[1], p.rgb[2]}}, {"extinction_per_mm", p.extinctionPerMm}});
  return j;
}

TransferFunction TransferFunction::ctSoftTissuePreset() {
  return create({{-1000, {0, 0, 0}, 0.0},
                 {10, {0, 0, 0}, 0.0},
                 {25, {0.85, 0.65, 0.45}, 0.02},
                 {45, {0.95, 0.8, 0.6}, 0.05},
                 {65, {1.0, 0.85, 0.2}, 0.25},
                 {90, {1.0, 0.9, 0.3}, 0.3},
                 {300, {0.9, 0.9, 0.9}, 0.02},
                 {2000, {1, 1, 1}, 0.05}})
      .value();
}

TransferFunction TransferFunction::mrPreset() {
  return create({{0, {0, 0, 0}, 0.0}, {150, {0, 0, 0}, 0.0}, {300, {0.8, 0.7, 0.6}, 0.03},
                 {500, {1.0, 0.9, 0.8}, 0.06}, {1200, {1, 1, 1}, 0.08}})
      .value();
}

std::vector<float> TransferFunction::table() const { return table_; }

std::array<double, 4> TransferFunction::tableLookup(double value) const {
  const double n = kTableSize;
  // Texture coordinate t in [0, 1] over the value range puts value min/max at the first/last
  // texel centre: t = (0.5 + i) / n with i = (v - min) / (max - min) * (n - 1).
  const double i = std::clamp((value - valueMin()) / (valueMax() - valueMin()), 0.0, 1.0) * (n - 1.0);
  const int i0 = std::min(int(std::floor(i)), kTableSize - 1), i1 = std::min(i0 + 1, kTableSize - 1);
  const double f = i - double(i0);
  std::array<double, 4> out{};
  for (int c = 0; c < 4; ++c)
    out[size_t(c)] = (1.0 - f) * table_[size_t(i0) * 4 + c] + f * table_[size_t(i1) * 4 + c];
  return out;
}

double TransferFunction::maxExtinction(double lo, double hi) const {
  if (hi < lo) std::swap(lo, hi);
  const double scale = double(kTableSize - 1) / (valueMax() - valueMin());
  const int i0 = std::clamp(int(std::floor((lo - valueMin()) * scale)), 0, kTableSize - 1);
  const int i1 = std::clamp(int(std::ceil((hi - valueMin()) * scale)), 0, kTableSize - 1);
  double m = 0.0;
  for (int i = i0; i <= i1; ++i) m = std::max(m, double(table_[size_t(i) * 4 + 3]));
  return m;
}

}  // namespace af::render

// Transfer function: physical value -> colour and extinction. Control points are interpolated
// linearly; the GPU table (kTableSize entries over [valueMin, valueMax]) is sampled with linear
// filtering, exactly as tableLookup() does on the CPU. Extinction tau (1/mm) rather than a
// per-sample opacity makes the opacity correction for the slice spacing exact:
// alpha = 1 - exp(-tau * ds).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/result.h"

namespace af::render {

struct TransferPoint {
  double value = 0.0;                 // physical (HU for CT)
  std::array<double, 3> rgb{1, 1, 1};  // 0..1, not premultiplied
  double extinctionPerMm = 0.0;       // tau >= 0
};

class TransferFunction {
 public:
  static constexpr int kTableSize = 256;
  // Points sorted by value (strictly increasing), finite, colours in [0, 1], tau in [0, 100].
  static Result<TransferFunction> create(std::vector<TransferPoint> points);
  static Result<TransferFunction> fromJson(const nlohmann::json& json);
  nlohmann::json toJson() const;
  // A soft-tissue preset for CT in HU (brain/tumour visible, air and CSF transparent, bone faint).
  static TransferFunction ctSoftTissuePreset();
  // The same idea for T1-like MR units of the phantom.
  static TransferFunction mrPreset();

  const std::vector<TransferPoint>& points() const { return points_; }
  double valueMin() const { return points_.front().value; }
  double valueMax() const { return points_.back().value; }
  // RGBA table: rgb and tau, table[i] at value valueMin + i (valueMax - valueMin) / (N - 1).
  std::vector<float> table() const;
  // Linear interpolation in the table at a physical value (clamped), as the GPU sampler does
  // with texel centres at (i + 0.5) / N.
  std::array<double, 4> tableLookup(double value) const;
  // Largest tau over [lo, hi] (for empty-space culling): conservative over the table.
  double maxExtinction(double lo, double hi) const;

 private:
  std::vector<TransferPoint> points_;
  std::vector<float> table_;
};

}  // namespace af::render

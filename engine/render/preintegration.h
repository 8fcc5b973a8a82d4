// Pre-integrated classification (Engel et al. 2001; seed 001's survey): the colour and opacity
// of a whole ray segment of length D whose value runs linearly from the front sample sf to the
// back sample sb, tabulated over (sf, sb). A slice then composites the exact (up to the
// table's resolution) emission-absorption integral of its segment instead of one point sample,
// so thin features and steep transfer functions do not alias between slices ("wood grain"),
// and fewer slices reach the same error.
#pragma once

#include <array>
#include <vector>

#include "render/transfer_function.h"

namespace af::render {

class PreintegrationTable {
 public:
  static constexpr int kSize = TransferFunction::kTableSize;  // sf and sb resolution
  // segmentMm: the slice spacing along the central ray; stepsPerSegment: quadrature steps.
  static PreintegrationTable build(const TransferFunction& tf, double segmentMm, int stepsPerSegment = 16);
  // The same from a point table (RGBA: rgb, tau; render/volume/transfer_tables.h) of any length,
  // into size x size entries: entry (f, b) runs from tf coordinate f / (size-1) to b / (size-1),
  // the point table interpolated linearly. The GPU twin is shaders/volume/preintegrate.comp.
  static PreintegrationTable build(const std::vector<float>& pointTable, double segmentMm, int stepsPerSegment,
                                   int size);
  int size() const { return size_; }

  double segmentMm() const { return segmentMm_; }
  // size x size RGBA, premultiplied colour and opacity of the segment; row = back sample,
  // column = front sample (texture coordinates (t(sf), t(sb))).
  const std::vector<float>& table() const { return table_; }
  // Bilinear lookup at table coordinates as the GPU sampler does (texel centres at (i+0.5)/N),
  // then the correction to the ray's actual segment length dsMm (the cone makes it longer than
  // segmentMm off the central ray): alpha' = 1 - (1 - alpha)^(ds / D), colour scaled alike.
  std::array<double, 4> lookup(double frontValue, double backValue, double dsMm, const TransferFunction& tf) const;

 private:
  double segmentMm_ = 1.0;
  int size_ = kSize;
  std::vector<float> table_;
};

}  // namespace af::render

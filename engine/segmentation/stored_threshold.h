// `physical value >= threshold` evaluated on stored voxel values, so the per-voxel passes
// compare native integers (vectorisable) instead of rescaling every voxel. The hysteresis and
// the masked iso-surface use this one definition, so a labelled voxel is always inside.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/volume.h"

namespace af::seg::detail {

template <typename T>
struct StoredAtLeast {
  using Cmp = std::conditional_t<std::is_floating_point_v<T>, double, int32_t>;
  Cmp lo{}, hi{};
  bool contains(T v) const { return (Cmp(v) >= lo) & (Cmp(v) <= hi); }
};

template <typename T>
StoredAtLeast<T> storedAtLeast(const Volume& volume, double physical) {
  const double slope = volume.rescaleSlope();
  const double stored = (physical - volume.rescaleIntercept()) / slope;
  StoredAtLeast<T> r;
  if constexpr (std::is_floating_point_v<T>) {
    const double inf = std::numeric_limits<double>::infinity();
    r.lo = slope > 0.0 ? stored : -inf;
    r.hi = slope > 0.0 ? inf : stored;
  } else {
    const double big = 1e9;  // beyond every 16-bit stored value, inside int32
    r.lo = int32_t(std::clamp(slope > 0.0 ? std::ceil(stored) : -big, -big, big));
    r.hi = int32_t(std::clamp(slope > 0.0 ? big : std::floor(stored), -big, big));
  }
  return r;
}

}  // namespace af::seg::detail

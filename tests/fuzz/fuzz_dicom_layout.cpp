// From slice headers to the series grid (io/dicom_series_layout.h), in process: 1-16 slice
// headers built from the input, each of the shape readSliceHeader guarantees (Rows/Columns
// 1..65535, 8/16 bits, signed or not, PixelSpacing > 0, orthonormal ImageOrientationPatient,
// finite ImagePositionPatient and rescale with slope != 0: any value a DS string can hold),
// usually agreeing with the first slice and sometimes not, with positions on a line, jittered,
// duplicated or anywhere. planSeriesLayout must return a layout or an error, never crash; a
// layout must describe exactly the slices it was given.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdlib>

#include "fuzz_util.h"
#include "io/dicom_series_layout.h"

namespace {

double finite(FuzzedDataProvider& in, double fallback) {
  const double v = in.ConsumeFloatingPoint<double>();
  return std::isfinite(v) ? v : fallback;
}

af::Vec3 vec(FuzzedDataProvider& in) { return af::Vec3(finite(in, 0.0), finite(in, 0.0), finite(in, 0.0)); }

// Orientation as readSliceHeader leaves it: two unit vectors within 1e-3 of orthogonal,
// normalised and re-orthogonalised; false when the input's pair would have been refused.
bool orientation(FuzzedDataProvider& in, af::io::SliceHeader& s) {
  if (in.ConsumeBool()) {  // an axis-aligned orientation, as most scanners write
    const int axes = in.ConsumeIntegralInRange(0, 5);
    const af::Vec3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    s.rowDirection = e[axes % 3] * (axes < 3 ? 1.0 : -1.0);
    s.columnDirection = e[(axes + 1) % 3];
    return true;
  }
  const af::Vec3 r = vec(in), c = vec(in);
  const double lr = glm::length(r), lc = glm::length(c);
  if (!(std::abs(lr - 1.0) < 1e-3 && std::abs(lc - 1.0) < 1e-3) || std::abs(glm::dot(r, c)) > 1e-3) {
    // Most random pairs fail those checks; make one that passes from the same numbers.
    const double a = finite(in, 0.3), b = finite(in, 0.2), g = finite(in, 0.1);
    s.rowDirection = af::Vec3(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
    const af::Vec3 helper = std::abs(s.rowDirection.z) < 0.9 ? af::Vec3(0, 0, 1) : af::Vec3(1, 0, 0);
    const af::Vec3 u = glm::normalize(glm::cross(s.rowDirection, helper));
    const af::Vec3 v = glm::cross(s.rowDirection, u);
    s.columnDirection = std::cos(g) * u + std::sin(g) * v;
  } else {
    s.rowDirection = r;
    s.columnDirection = c;
  }
  s.rowDirection = glm::normalize(s.rowDirection);
  s.columnDirection =
      glm::normalize(s.columnDirection - glm::dot(s.columnDirection, s.rowDirection) * s.rowDirection);
  return std::isfinite(s.rowDirection.x + s.rowDirection.y + s.rowDirection.z + s.columnDirection.x +
                       s.columnDirection.y + s.columnDirection.z);
}

double positive(FuzzedDataProvider& in) {
  const double v = std::abs(finite(in, 1.0));
  return v > 0.0 ? v : 1.0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const size_t n = in.ConsumeIntegralInRange<size_t>(1, 16);
  af::io::SliceHeader base;
  base.seriesUid = "1.2.3";
  base.rows = in.ConsumeIntegralInRange<int64_t>(1, 65535);
  base.columns = in.ConsumeIntegralInRange<int64_t>(1, 65535);
  base.bitsAllocated = in.ConsumeBool() ? 16 : 8;
  base.pixelRepresentation = in.ConsumeBool() ? 1 : 0;
  base.rowSpacingMm = positive(in);
  base.columnSpacingMm = positive(in);
  if (!orientation(in, base)) return 0;
  base.positionLps = vec(in);
  const af::Vec3 step = vec(in);
  base.rescaleSlope = finite(in, 1.0);
  if (base.rescaleSlope == 0.0) base.rescaleSlope = 1.0;
  base.rescaleIntercept = finite(in, 0.0);
  base.sliceThicknessMm = finite(in, 0.0);
  base.spacingBetweenSlicesMm = finite(in, 0.0);

  std::vector<af::io::SliceHeader> slices;
  for (size_t k = 0; k < n; ++k) {
    af::io::SliceHeader s = base;
    s.path = "/series/IM" + std::to_string(k) + ".dcm";
    s.positionLps = base.positionLps + double(k) * step;
    switch (in.ConsumeIntegralInRange(0, 15)) {  // mostly a clean stack; sometimes one field differs
      case 1: s.positionLps += vec(in); break;
      case 2: s.positionLps = vec(in); break;
      case 3: s.rows = in.ConsumeIntegralInRange<int64_t>(1, 65535); break;
      case 4: s.rowSpacingMm = positive(in); break;
      case 5: if (!orientation(in, s)) return 0; break;
      case 6: s.bitsAllocated = 24 - s.bitsAllocated; break;
      case 7: s.rescaleSlope = finite(in, 2.0); if (s.rescaleSlope == 0.0) s.rescaleSlope = 2.0; break;
      case 8: if (k > 0) s.positionLps = slices[k - 1].positionLps; break;
      default: break;
    }
    slices.push_back(s);
  }
  af::fuzz::noThrow("planSeriesLayout", [&] {
    auto layout = af::io::planSeriesLayout("/series", slices);
    if (layout.ok() && (layout->dims.z != int64_t(n) || slices.size() != n)) {
      std::fprintf(stderr, "layout of %zu slices has %lld\n", n, (long long)layout->dims.z);
      std::abort();
    }
  });
  return 0;
}

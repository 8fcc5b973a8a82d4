// Helpers shared by the geometry tests.
#pragma once

#include <catch2/catch.hpp>
#include <cmath>

#include "core/math.h"
#include "geometry/carm_geometry.h"

namespace af::geometry::test {

// A non-square detector with non-square pixels, so that swapped axes or pitches show.
inline CarmPose testPose(double primaryDeg, double secondaryDeg) {
  CarmPose p;
  p.primaryDeg = primaryDeg;
  p.secondaryDeg = secondaryDeg;
  p.sidMm = 1200.0;
  p.sodMm = 800.0;
  p.detectorWidthPx = 1000;
  p.detectorHeightPx = 800;
  p.pixelPitchMm = Vec2(0.2, 0.25);
  return p;
}

inline CarmGeometry geometryOf(const CarmPose& pose, const CalibrationTable* calibration = nullptr) {
  auto g = computeCarmGeometry(pose, calibration);
  INFO((g.ok() ? std::string() : g.error().message));
  REQUIRE(g.ok());
  return g.value();
}

inline double maxAbsDiff(const Mat4& a, const Mat4& b) {
  double e = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) e = std::max(e, std::abs(a[c][r] - b[c][r]));
  return e;
}

inline double det3(const Mat4& m) { return glm::determinant(Mat3(m)); }

}  // namespace af::geometry::test

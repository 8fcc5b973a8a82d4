// Smooth centrelines: cubic Bezier and Catmull-Rom curves, resampled to (nearly) equal arc-length
// steps so that the tube pieces between neighbouring points are short and uniform. The first and
// last points are exactly the curve's end points, which is what keeps children attached to their
// parents bit-exactly.
#pragma once

#include <vector>

#include "core/math.h"

namespace af::sim {

// Equal-arc-length resampling of a polyline: n = max(2, ceil(length / stepMm) + 1) points.
std::vector<Vec3> resamplePolyline(const std::vector<Vec3>& densePoints, double stepMm);

// Cubic Bezier p0 -> p3 with inner control points p1, p2, resampled at stepMm.
std::vector<Vec3> sampleCubicBezier(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3,
                                    double stepMm);

// Uniform Catmull-Rom spline through every control point (ends extrapolated by reflection),
// resampled at stepMm. Needs at least two control points.
std::vector<Vec3> sampleCatmullRom(const std::vector<Vec3>& controlPoints, double stepMm);

double polylineLengthMm(const std::vector<Vec3>& points);

}  // namespace af::sim

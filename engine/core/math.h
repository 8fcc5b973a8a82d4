// Math types: glm in double precision for geometry (4x4 on column vectors, aFromB naming),
// float only where data goes to the GPU.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#define GLM_FORCE_DEPTH_ZERO_TO_ONE
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace af {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Vec4 = glm::dvec4;
using Mat3 = glm::dmat3;
using Mat4 = glm::dmat4;

inline Vec3 transformPoint(const Mat4& m, const Vec3& p) {
  const Vec4 r = m * Vec4(p, 1.0);
  return Vec3(r) / r.w;
}
inline Vec3 transformVector(const Mat4& m, const Vec3& v) { return Vec3(m * Vec4(v, 0.0)); }

bool allFinite(const Mat4& m);
inline bool allFinite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Row-major nested array, as written in JSON files ({"moving_from_fixed": [[r0],[r1],...]}).
using RowMajor4 = std::array<std::array<double, 4>, 4>;
RowMajor4 toRowMajor(const Mat4& m);
Mat4 fromRowMajor(const RowMajor4& rows);

// Rigid transform from a rotation (axis-angle vector in radians, |v| = angle) and translation.
Mat4 rigidFromRotationVector(const Vec3& rotationVectorRad, const Vec3& translationMm);
Mat4 rotationX(double angleRad);
Mat4 rotationY(double angleRad);
Mat4 rotationZ(double angleRad);

// Largest absolute deviation of R^T R from the identity over the upper-left 3x3 block.
double orthonormalityError(const Mat4& m);

constexpr double kPi = 3.14159265358979323846;
inline double degToRad(double deg) { return deg * kPi / 180.0; }
inline double radToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace af

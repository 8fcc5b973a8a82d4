#include "core/math.h"

#include <algorithm>

namespace af {

bool allFinite(const Mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

RowMajor4 toRowMajor(const Mat4& m) {
  RowMajor4 rows{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) rows[r][c] = m[c][r];
  return rows;
}

Mat4 fromRowMajor(const RowMajor4& rows) {
  Mat4 m(1.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = rows[r][c];
  return m;
}

Mat4 rigidFromRotationVector(const Vec3& rotationVectorRad, const Vec3& translationMm) {
  const double angle = glm::length(rotationVectorRad);
  Mat4 m(1.0);
  if (angle > 0.0) {
    // Rodrigues: R = I + sin(a) K + (1 - cos(a)) K^2 with K the cross-product matrix of the axis.
    const Vec3 k = rotationVectorRad / angle;
    const double s = std::sin(angle), c1 = 1.0 - std::cos(angle);
    const Mat3 kx(0.0, k.z, -k.y, -k.z, 0.0, k.x, k.y, -k.x, 0.0);  // column-major
    const Mat3 r = Mat3(1.0) + s * kx + c1 * (kx * kx);
    m = Mat4(r);
  }
  m[3] = Vec4(translationMm, 1.0);
  return m;
}

Mat4 rotationX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat4 m(1.0);
  m[1][1] = c; m[1][2] = s;
  m[2][1] = -s; m[2][2] = c;
  return m;
}

Mat4 rotationY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat4 m(1.0);
  m[0][0] = c; m[0][2] = -s;
  m[2][0] = s; m[2][2] = c;
  return m;
}

Mat4 rotationZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat4 m(1.0);
  m[0][0] = c; m[0][1] = s;
  m[1][0] = -s; m[1][1] = c;
  return m;
}

double orthonormalityError(const Mat4& m) {
  const Mat3 r(m);
  const Mat3 d = glm::transpose(r) * r - Mat3(1.0);
  double e = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int rr = 0; rr < 3; ++rr) e = std::max(e, std::abs(d[c][rr]));
  return e;
}

}  // namespace af

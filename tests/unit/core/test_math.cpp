#include <catch2/catch.hpp>

#include "core/math.h"

using namespace af;

TEST_CASE("elementary rotations are right-handed in RAS", "[core][math]") {
  // Rz(90) turns +x (right) into +y (anterior).
  const Vec3 a = transformVector(rotationZ(degToRad(90)), {1, 0, 0});
  CHECK(a.x == Approx(0).margin(1e-15));
  CHECK(a.y == Approx(1));
  // Rx(90) turns +y into +z.
  const Vec3 b = transformVector(rotationX(degToRad(90)), {0, 1, 0});
  CHECK(b.z == Approx(1));
  // Ry(90) turns +z into +x.
  const Vec3 c = transformVector(rotationY(degToRad(90)), {0, 0, 1});
  CHECK(c.x == Approx(1));
}

TEST_CASE("rotation vector matches elementary rotations", "[core][math]") {
  const Mat4 r = rigidFromRotationVector({0, 0, degToRad(30)}, {1, 2, 3});
  const Mat4 e = rotationZ(degToRad(30));
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) CHECK(r[c][k] == Approx(e[c][k]).margin(1e-15));
  CHECK(Vec3(r[3]) == Vec3(1, 2, 3));
  CHECK(orthonormalityError(rigidFromRotationVector({0.3, -1.2, 0.7}, {})) < 1e-15);
}

TEST_CASE("row-major conversion is the transpose of glm's column storage", "[core][math]") {
  Mat4 m(1.0);
  m[3] = Vec4(5, 6, 7, 1);  // translation column
  const RowMajor4 rows = toRowMajor(m);
  CHECK(rows[0][3] == 5);
  CHECK(rows[2][3] == 7);
  CHECK(fromRowMajor(rows) == m);
}

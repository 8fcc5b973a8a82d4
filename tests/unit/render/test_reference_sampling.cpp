// The reference's interpolation and gradients against closed forms: trilinear as core/sampling.h
// defines it, the cubic B-spline's reproduction of constants and linear fields and its impulse
// response, and exact gradients of linear fields on an oblique anisotropic grid in world units.
#include <catch2/catch.hpp>

#include "core/sampling.h"
#include "reference_test_util.h"
#include "render/reference/reference_sampling.h"

using namespace af;
using namespace af::render;
using namespace af::render::reference;
using namespace af::render::reference::test;

namespace {

// Rotation about (1, 2, 3) by 0.7 rad, spacing 0.4 x 0.7 x 1.3 mm, origin off zero: a swapped
// axis, a missing transpose or an ignored spacing all change the world gradient.
Mat4 obliqueGrid() {
  const Mat4 r = glm::rotate(Mat4(1.0), 0.7, glm::normalize(Vec3(1.0, 2.0, 3.0)));
  return glm::translate(Mat4(1.0), Vec3(-12.5, 4.0, 30.25)) * r * glm::scale(Mat4(1.0), Vec3(0.4, 0.7, 1.3));
}

// A field linear in voxel coordinates with dyadic coefficients: exact in float at integer p.
const Vec3 kVoxelSlope(0.5, -1.25, 2.0);
constexpr double kOffset = 3.0;
double linearField(int64_t i, int64_t j, int64_t k) {
  return kVoxelSlope.x * double(i) + kVoxelSlope.y * double(j) + kVoxelSlope.z * double(k) + kOffset;
}

}  // namespace

TEST_CASE("reference trilinear reads equal core sampleTrilinear, inside and beyond the grid", "[render][reference]") {
  auto created = Volume::create({7, 5, 4}, VoxelType::Int16, obliqueGrid(), 0.75, -20.0);
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  for (int64_t n = 0; n < v.voxelCount(); ++n) v.setStored(n, double((n * 7919) % 401) - 200.0);
  const ScalarGrid grid = ScalarGrid::fromVolume(v);
  // Values reach about 170; two weighted sums of 8 taps in a different order differ by a few
  // ulps of that, far below 1e-10.
  for (double x = -1.3; x <= 7.4; x += 0.37)
    for (double y = -0.9; y <= 5.2; y += 0.41)
      for (double z = -0.6; z <= 4.1; z += 0.53) CHECK(grid.linear({x, y, z}) == Approx(sampleTrilinear(v, {x, y, z})).margin(1e-10));
}

TEST_CASE("cubic B-spline reproduces constants everywhere and linear fields in the interior", "[render][reference]") {
  const Dims3 dims{9, 8, 10};
  const ScalarGrid constant = ScalarGrid::fromVolume(makeVolume(dims, unitGrid(), [](auto, auto, auto) { return 42.5; }));
  const ScalarGrid linear = ScalarGrid::fromVolume(makeVolume(dims, unitGrid(), linearField));
  for (double x = -1.0; x <= 9.0; x += 0.29)
    for (double y = -1.0; y <= 8.0; y += 0.31)
      for (double z = -1.0; z <= 10.0; z += 0.37) {
        // The four weights sum to 1 per axis (to rounding): 42.5 times a few ulps.
        CHECK(constant.cubic({x, y, z}) == Approx(42.5).margin(1e-12));
        // Degree-1 reproduction needs all four taps unclamped: floor(p) - 1 >= 0 and
        // floor(p) + 2 <= n - 1 on every axis.
        const bool interior = x >= 1.0 && x < dims.x - 2.0 && y >= 1.0 && y < dims.y - 2.0 && z >= 1.0 && z < dims.z - 2.0;
        if (interior) CHECK(linear.cubic({x, y, z}) == Approx(glm::dot(kVoxelSlope, Vec3(x, y, z)) + kOffset).margin(1e-12));
      }
}

TEST_CASE("cubic B-spline of an impulse is (2/3)^3 at its centre and (1/6)(2/3)^2 one voxel off", "[render][reference]") {
  // The 1-D uniform cubic B-spline is 4/6 at 0 and 1/6 at +-1; the 3-D kernel is the product.
  const ScalarGrid g = ScalarGrid::fromVolume(
      makeVolume({11, 11, 11}, unitGrid(), [](auto i, auto j, auto k) { return i == 5 && j == 5 && k == 5 ? 1.0 : 0.0; }));
  CHECK(g.cubic({5, 5, 5}) == Approx(8.0 / 27.0).margin(1e-15));
  CHECK(g.cubic({6, 5, 5}) == Approx(4.0 / 54.0).margin(1e-15));
  CHECK(g.cubic({6, 4, 5}) == Approx(1.0 / 54.0).margin(1e-15));
  CHECK(g.cubic({7, 5, 5}) == Approx(0.0).margin(1e-15));  // the kernel's support is (-2, 2)
  // Nearest and trilinear at the centre give the voxel itself.
  CHECK(g.linear({5, 5, 5}) == 1.0);
  CHECK(g.nearest({5.49, 4.51, 5.2}) == 1.0);
  CHECK(g.nearest({5.51, 5, 5}) == 0.0);
}

TEST_CASE("central and Sobel gradients of a linear field are exact in world units on an oblique anisotropic grid",
          "[render][reference]") {
  const Dims3 dims{16, 16, 16};
  const Volume vol = makeVolume(dims, obliqueGrid(), linearField);
  // value = a . p + b with p = voxelFromWorld x: d value / d x = (voxelFromWorld's 3x3)^T a
  // = (worldFromVoxel's 3x3)^-T a, derived here from worldFromVoxel, not the code's matrix.
  const Vec3 expected = glm::inverse(glm::transpose(Mat3(obliqueGrid()))) * kVoxelSlope;
  for (Interpolation interp : {Interpolation::Nearest, Interpolation::Linear, Interpolation::Cubic})
    for (GradientOperator op : {GradientOperator::CentralDifference, GradientOperator::Sobel}) {
      VolumeRenderSettings s;
      s.interpolation = interp;
      s.gradient = op;
      auto caster = ReferenceRayCaster::create(vol, s);
      REQUIRE(caster.ok());
      // Taps at +-1 voxel of cubic reads (which reach 2 more) stay unclamped for p in [3, n - 5).
      for (double x = 3.0; x < 11.0; x += 0.77)
        for (double y = 3.0; y < 11.0; y += 0.83)
          for (double z = 3.0; z < 11.0; z += 0.91) {
            const Vec3 world = transformPoint(obliqueGrid(), {x, y, z});
            const Vec3 g = caster->gradientAt(world);
            INFO(interpolationName(interp) << " sobel " << (op == GradientOperator::Sobel) << " at " << x << " " << y << " " << z);
            // Values are below 60 and spacing above 0.4 mm: rounding stays near 1e-13.
            CHECK(glm::length(g - expected) < 1e-9);
            if (interp != Interpolation::Nearest)
              CHECK(caster->valueAt(world) == Approx(glm::dot(kVoxelSlope, Vec3(x, y, z)) + kOffset).margin(1e-9));
          }
    }
}

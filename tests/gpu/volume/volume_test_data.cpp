#include "gpu/volume/volume_test_data.h"

#include <algorithm>
#include <cmath>

namespace af::test {

Volume makeVesselVolume(int n) {
  const Mat4 worldFromVoxel = rigidFromRotationVector({0.15, -0.2, 0.35}, {-10.0, 4.0, 12.0}) *
                              Volume::axisAlignedWorldFromVoxel({0.8, 0.9, 1.1}, {-0.4 * n, -0.45 * n, -0.55 * n});
  Volume v = Volume::create({n, n, n}, VoxelType::Int16, worldFromVoxel, 0.5, -100.0).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = double(i) / n, y = double(j) / n, z = double(k) / n;
        // A tube along z, a curved tube, and a blob ("aneurysm").
        const double d1 = std::hypot(x - 0.5, y - 0.45) / 0.06;
        const double d2 = std::hypot(x - 0.3 - 0.2 * z * z, z - 0.6) / 0.04;
        const double d3 = std::hypot(x - 0.7, y - 0.7, z - 0.35) / 0.09;
        double f = 0.0;
        for (double d : {d1, d2, d3}) f = std::max(f, 1.0 / (1.0 + std::exp(6.0 * (d - 1.0))));
        const double noise = 0.01 * std::sin(12.9898 * i + 78.233 * j + 37.719 * k);
        // Physical 0 .. 400 (stored = (physical + 100) / 0.5).
        v.setStored(v.index(i, j, k), (400.0 * std::clamp(f + noise, 0.0, 1.0) + 100.0) / 0.5);
      }
  return v;
}

Volume makeLinearVolume(const Vec3& g, double offset, int n) {
  const Mat4 worldFromVoxel = rigidFromRotationVector({0.3, 0.1, -0.25}, {2.0, -3.0, 1.0}) *
                              Volume::axisAlignedWorldFromVoxel({1.0, 0.7, 1.3}, {-0.5 * n, -0.35 * n, -0.65 * n});
  Volume v = Volume::create({n, n, n}, VoxelType::Float32, worldFromVoxel).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 w = transformPoint(worldFromVoxel, Vec3(i, j, k));
        v.data<float>()[v.index(i, j, k)] = float(glm::dot(g, w) + offset);
      }
  return v;
}

std::unique_ptr<geometry::Camera> orbitCamera(const Volume& volume, double azimuthDeg, double elevationDeg, int width,
                                              int height, bool orthographic) {
  Vec3 lo, hi;
  volume.worldBounds(lo, hi);
  geometry::OrbitParams p;
  p.centerMm = 0.5 * (lo + hi);
  p.fitRadiusMm = 0.5 * glm::length(hi - lo);
  p.azimuthDeg = azimuthDeg;
  p.elevationDeg = elevationDeg;
  p.width = width;
  p.height = height;
  p.orthographic = orthographic;
  return geometry::makeOrbitCamera(p).value();
}

render::VolumeRenderSettings vesselDvrSettings() {
  render::VolumeRenderSettings s;
  s.transferFunction = render::TransferFunction::create({{0.0, {0.0, 0.0, 0.0}, 0.0},
                                                         {120.0, {0.6, 0.1, 0.1}, 0.0},
                                                         {200.0, {0.9, 0.3, 0.2}, 0.4},
                                                         {400.0, {1.0, 0.9, 0.8}, 1.5}})
                           .value();
  s.stepMm = 0.4;
  s.windowLow = 0.0;
  s.windowHigh = 400.0;
  s.isoValue = 200.0;
  s.cvpThreshold = 150.0;
  s.attenuation = {0.001, 0.0};
  return s;
}

render::TransferWidgets vesselWidgets() {
  using W = render::TransferWidget;
  return render::TransferWidgets::create({W::triangle(200.0, 120.0, 0.0, 400.0, {0.2, 0.9, 0.3}, 0.8),
                                          W::box(300.0, 420.0, 0.0, 150.0, 30.0, 40.0, {0.3, 0.3, 1.0}, 1.2)})
      .value();
}

std::unique_ptr<geometry::Camera> angioscopyCamera(const Volume& volume, int width, int height) {
  const double n = double(volume.dims().x);
  geometry::PinholeParams p;
  p.eyeMm = transformPoint(volume.worldFromVoxel(), Vec3(0.5 * n, 0.45 * n, 0.2 * n));
  p.direction = Vec3(volume.worldFromVoxel()[2]);
  p.up = Vec3(volume.worldFromVoxel()[1]);
  p.fovDeg = 90.0;
  p.width = width;
  p.height = height;
  p.nearMm = 0.2;
  return std::make_unique<geometry::PinholeCamera>(geometry::PinholeCamera::create(p).value());
}

render::VolumeRenderSettings angioscopySettings() {
  render::VolumeRenderSettings s;
  s.transferFunction = render::TransferFunction::create({{0.0, {0.6, 0.25, 0.2}, 3.0},
                                                         {180.0, {0.85, 0.45, 0.35}, 3.0},
                                                         {260.0, {0.95, 0.7, 0.6}, 0.0},
                                                         {400.0, {1.0, 1.0, 1.0}, 0.0}})
                           .value();
  s.stepMm = 0.2;
  s.depthShading = 0.6;
  s.depthNearMm = 0.0;
  s.depthFarMm = 40.0;
  return s;
}

double maxAbsDifference(const Image& a, const Image& b, int channels) {
  double e = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < channels; ++c) e = std::max(e, std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c))));
  return e;
}

double meanAlpha(const Image& rgba) {
  double sum = 0.0;
  for (int y = 0; y < rgba.height; ++y)
    for (int x = 0; x < rgba.width; ++x) sum += rgba.at(x, y, 3);
  return sum / (double(rgba.width) * double(rgba.height));
}

render::TransferFunction transparentTf(double low, double high) {
  return render::TransferFunction::create({{low, {0, 0, 0}, 0.0}, {high, {0, 0, 0}, 0.0}}).value();
}

}  // namespace af::test

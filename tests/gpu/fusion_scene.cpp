#include "gpu/fusion_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace af::test {

geometry::CarmGeometry smallCarm(double primaryDeg, double secondaryDeg, int pixels) {
  geometry::CarmPose pose;
  pose.primaryDeg = primaryDeg;
  pose.secondaryDeg = secondaryDeg;
  pose.sidMm = 1200;
  pose.sodMm = 800;
  pose.detectorWidthPx = pose.detectorHeightPx = pixels;
  // 144 mm of detector: 96 mm at the isocenter (magnification 1.5).
  pose.pixelPitchMm = {144.0 / pixels, 144.0 / pixels};
  return geometry::computeCarmGeometry(pose).value();
}

Mesh sphereMesh(const Vec3& c, double r, int rings, int segments) {
  // A closed UV sphere (one vertex per pole), triangles outward and counter-clockwise seen
  // from outside, so the fusion pass culls its back faces.
  Mesh m;
  auto addVertex = [&](double theta, double phi) {
    const Vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    m.positionsMm.push_back(glm::vec3(c + r * n));
    m.normals.push_back(glm::vec3(n));
  };
  addVertex(0.0, 0.0);
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) addVertex(kPi * double(i) / rings, 2.0 * kPi * double(j) / segments);
  addVertex(kPi, 0.0);
  const uint32_t north = 0, south = uint32_t(m.positionsMm.size() - 1);
  auto idx = [&](int i, int j) { return uint32_t(1 + (i - 1) * segments + (j % segments)); };  // ring i in 1..rings-1
  for (int j = 0; j < segments; ++j) {
    m.indices.insert(m.indices.end(), {north, idx(1, j), idx(1, j + 1)});
    m.indices.insert(m.indices.end(), {south, idx(rings - 1, j + 1), idx(rings - 1, j)});
  }
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.indices.insert(m.indices.end(), {idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)});
    }
  return m;
}

Volume obliqueShellVolume(const Vec3& offsetMm) {
  const Mat4 worldFromVoxel = glm::translate(Mat4(1.0), offsetMm) * rigidFromRotationVector({0.1, 0.4, -0.2}, {-20, -18, -15}) *
                              Volume::axisAlignedWorldFromVoxel({0.9, 0.8, 1.3}, {0, 0, 0});
  Volume v = Volume::create({48, 44, 26}, VoxelType::Int16, worldFromVoxel).value();
  for (int k = 0; k < 26; ++k)
    for (int j = 0; j < 44; ++j)
      for (int i = 0; i < 48; ++i) {
        const double r = std::hypot(i - 24.0, j - 22.0, (k - 13.0) * 1.5);
        const double hu = r < 18 ? (r > 15 ? 1200.0 : 40.0 + 30.0 * std::sin(0.5 * i) * std::cos(0.3 * j)) : -1000.0;
        v.setStored(v.index(i, j, k), hu);
      }
  return v;
}

Volume tissueBall(const Vec3& center, double spacingMm) {
  const int n = 40;
  const Vec3 origin = center - Vec3(spacingMm * (n - 1) / 2.0);
  Volume v = Volume::create({n, n, n}, VoxelType::Int16, Volume::axisAlignedWorldFromVoxel(Vec3(spacingMm), origin)).value();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double r = glm::length(origin + spacingMm * Vec3(i, j, k) - center);
        v.setStored(v.index(i, j, k), r < 12 ? 80.0 : (r < 32 ? 40.0 : -1000.0));
      }
  return v;
}

std::vector<double> rasterizeMeshDepth(const geometry::CarmGeometry& g, const Mesh& mesh) {
  std::vector<double> depth(size_t(g.widthPx) * g.heightPx, std::numeric_limits<double>::infinity());
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    geometry::ProjectedPoint p[3];
    for (int k = 0; k < 3; ++k) p[k] = geometry::project(g, Vec3(mesh.positionsMm[mesh.indices[t * 3 + k]]));
    // Pixel (u, v) centres are at integer coordinates in this convention.
    const double minU = std::min({p[0].pixel.x, p[1].pixel.x, p[2].pixel.x});
    const double maxU = std::max({p[0].pixel.x, p[1].pixel.x, p[2].pixel.x});
    const double minV = std::min({p[0].pixel.y, p[1].pixel.y, p[2].pixel.y});
    const double maxV = std::max({p[0].pixel.y, p[1].pixel.y, p[2].pixel.y});
    const auto edge = [](const Vec2& a, const Vec2& b, const Vec2& c) {
      return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    };
    const double area = edge(p[0].pixel, p[1].pixel, p[2].pixel);
    if (area == 0.0) continue;
    for (int v = std::max(0, int(std::ceil(minV))); v <= std::min(g.heightPx - 1, int(std::floor(maxV))); ++v)
      for (int u = std::max(0, int(std::ceil(minU))); u <= std::min(g.widthPx - 1, int(std::floor(maxU))); ++u) {
        const Vec2 q(u, v);
        const double w0 = edge(p[1].pixel, p[2].pixel, q) / area, w1 = edge(p[2].pixel, p[0].pixel, q) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        // Perspective-correct depth: 1/d interpolates linearly in screen space.
        const double invD = w0 / p[0].depthMm + w1 / p[1].depthMm + w2 / p[2].depthMm;
        double& d = depth[size_t(v) * g.widthPx + u];
        d = std::min(d, 1.0 / invD);
      }
  }
  return depth;
}

Image testFluoroFrame(int w, int h, int frameIndex) {
  Image f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double disc = std::hypot(x - 0.3 * w - frameIndex, y - 0.6 * h) < 0.12 * w ? 0.3 : 0.0;
      const double noise = 0.05 * std::sin(12.9898 * x + 78.233 * y + 3.1 * frameIndex);
      f.at(x, y) = float(std::clamp(0.2 + 0.5 * double(x) / w + disc + noise, 0.0, 1.0));
    }
  return f;
}

}  // namespace af::test

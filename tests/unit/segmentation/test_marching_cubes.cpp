#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/mesh_topology.h"
#include "implicit_shapes.h"
#include "segmentation/marching_cubes.h"

using namespace af;
using namespace af::seg;
using namespace af::seg::test;

namespace {

Mesh extractOrFail(const Volume& v, double iso, IsoSurfaceOptions o = {}) {
  auto r = extractIsoSurface(v, iso, o);
  if (!r.ok()) FAIL(r.error().message);
  return std::move(r).value();
}

void requireClosedOriented(const Mesh& m, int64_t euler) {
  const MeshTopology t = analyzeTopology(m);
  CHECK(t.boundaryEdges == 0);
  CHECK(t.nonManifoldEdges == 0);
  CHECK(t.nonManifoldVertices == 0);
  CHECK(t.misorientedEdges == 0);
  CHECK(t.degenerateTriangles == 0);
  CHECK(t.unreferencedVertices == 0);
  CHECK(t.eulerCharacteristic == euler);
  CHECK(t.consistentlyOriented());
}

}  // namespace

TEST_CASE("a sampled sphere gives a closed genus-0 surface with the analytic area and volume", "[mc]") {
  const double r = 18.0;  // voxels of 1 mm
  const Volume v = sampleField(Dims3{48, 48, 48}, Volume::axisAlignedWorldFromVoxel(Vec3(1.0), Vec3(-23.5)),
                               sphereField(Vec3(0.3, -0.2, 0.1), r));
  const Mesh m = extractOrFail(v, 0.0);
  requireClosedOriented(m, 2);
  CHECK(analyzeTopology(m).components == 1);
  CHECK(surfaceAreaMm2(m) == Approx(4.0 * kPiTest * r * r).epsilon(0.01));
  CHECK(enclosedVolumeMm3(m) == Approx(4.0 / 3.0 * kPiTest * r * r * r).epsilon(0.01));
}

TEST_CASE("a sampled torus gives a closed genus-1 surface with the analytic area and volume", "[mc]") {
  const double R = 20.0, r = 8.0;
  const Volume v = sampleField(Dims3{64, 64, 28}, Volume::axisAlignedWorldFromVoxel(Vec3(1.0), Vec3(-31.5, -31.5, -13.5)),
                               torusField(Vec3(0.25, 0.1, -0.3), R, r));
  const Mesh m = extractOrFail(v, 0.0);
  requireClosedOriented(m, 0);
  CHECK(surfaceAreaMm2(m) == Approx(4.0 * kPiTest * kPiTest * R * r).epsilon(0.01));
  CHECK(enclosedVolumeMm3(m) == Approx(2.0 * kPiTest * kPiTest * R * r * r).epsilon(0.01));
}

TEST_CASE("random fields exercise every ambiguous case and still give closed oriented surfaces", "[mc]") {
  for (uint32_t seed : {1u, 2u, 3u}) {
    auto created = Volume::create(Dims3{23, 19, 17}, VoxelType::Float32, Mat4(1.0));
    REQUIRE(created.ok());
    Volume v = std::move(created).value();
    uint32_t state = seed * 2654435761u;
    float* d = v.data<float>();
    for (int64_t i = 0; i < v.voxelCount(); ++i) {
      state = state * 1664525u + 1013904223u;
      d[i] = float(state >> 8) / float(1u << 24) - 0.5f;
    }
    const Mesh m = extractOrFail(v, 0.0);
    const MeshTopology t = analyzeTopology(m);
    CHECK(t.triangles > 1000);
    CHECK(t.consistentlyOriented());
    CHECK(t.unreferencedVertices == 0);
    CHECK(enclosedVolumeMm3(m) > 0.0);
    // Closed surfaces: the total Euler characteristic is even (sum of 2 - 2g per component).
    CHECK(t.eulerCharacteristic % 2 == 0);
  }
}

TEST_CASE("the mesh is bit-identical for 1, 2 and 4 threads", "[mc][determinism]") {
  const Volume v = sampleField(Dims3{61, 47, 53}, Volume::axisAlignedWorldFromVoxel(Vec3(1.0), Vec3(-30.0, -23.0, -26.0)),
                               torusField(Vec3(0.3, 0.2, 0.1), 15.0, 6.0));
  IsoSurfaceOptions o;
  o.threads = 1;
  const Mesh one = extractOrFail(v, 0.0, o);
  for (int threads : {2, 4}) {
    o.threads = threads;
    CHECK(identicalMeshes(one, extractOrFail(v, 0.0, o)));
  }
}

TEST_CASE("an oblique anisotropic worldFromVoxel gives the transformed surface", "[mc][geometry]") {
  // Grid axes rotated and scaled; the sphere is sampled in world, so its mesh must come out as
  // the same world sphere with outward winding and outward normals.
  const Vec3 spacing(0.8, 1.1, 1.4);
  Mat4 m = rigidFromRotationVector(Vec3(0.3, -0.5, 0.8), Vec3(5.0, -3.0, 12.0)) *
           glm::scale(Mat4(1.0), spacing);
  const Vec3 center = transformPoint(m, Vec3(30.0, 22.0, 17.0));
  const double r = 16.0;
  for (bool mirror : {false, true}) {
    Mat4 w = m;
    if (mirror) w = m * glm::scale(Mat4(1.0), Vec3(-1.0, 1.0, 1.0)) * glm::translate(Mat4(1.0), Vec3(-60.0, 0.0, 0.0));
    const Volume v = sampleField(Dims3{61, 45, 35}, w, sphereField(center, r));
    const Mesh mesh = extractOrFail(v, 0.0);
    requireClosedOriented(mesh, 2);
    CHECK(enclosedVolumeMm3(mesh) == Approx(4.0 / 3.0 * kPiTest * r * r * r).epsilon(0.01));
    CHECK(surfaceAreaMm2(mesh) == Approx(4.0 * kPiTest * r * r).epsilon(0.01));
    double maxRadial = 0.0, minNormalDot = 1.0;
    for (size_t i = 0; i < mesh.vertexCount(); ++i) {
      const Vec3 d = Vec3(mesh.positionsMm[i]) - center;
      maxRadial = std::max(maxRadial, std::fabs(glm::length(d) - r));
      minNormalDot = std::min(minNormalDot, glm::dot(glm::normalize(d), Vec3(mesh.normals[i])));
    }
    CHECK(maxRadial < 0.1);
    CHECK(minNormalDot > 0.99);
  }
}

TEST_CASE("surfaces touching the grid border close on the grid's outer faces", "[mc]") {
  auto created = Volume::create(Dims3{10, 8, 6}, VoxelType::UInt8, Volume::axisAlignedWorldFromVoxel(Vec3(2.0), Vec3(0.0)));
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  std::fill(v.bytes().begin(), v.bytes().end(), uint8_t(200));
  const Mesh m = extractOrFail(v, 100.0);
  requireClosedOriented(m, 2);
  // Outer faces: centres +- half a voxel: a 20 x 16 x 12 mm box (its edges chamfered by the
  // cut corners of marching cubes, legs of half a voxel).
  Vec3 lo, hi;
  REQUIRE(meshBounds(m, lo, hi));
  CHECK(lo.x == Approx(-1.0));
  CHECK(hi.x == Approx(19.0));
  CHECK(lo.z == Approx(-1.0));
  CHECK(hi.z == Approx(11.0));
  CHECK(enclosedVolumeMm3(m) < 20.0 * 16.0 * 12.0);
  CHECK(enclosedVolumeMm3(m) > 20.0 * 16.0 * 12.0 - 0.5 * 4.0 * (20.0 + 16.0 + 12.0));
}

TEST_CASE("a mask restricts the surface to the masked voxels", "[mc]") {
  const Volume v = sampleField(Dims3{40, 40, 40}, Mat4(1.0), sphereField(Vec3(19.5), 12.0));
  auto maskCreated = Volume::create(v.dims(), VoxelType::UInt8, v.worldFromVoxel());
  REQUIRE(maskCreated.ok());
  Volume mask = std::move(maskCreated).value();
  for (int64_t k = 0; k < 40; ++k)
    for (int64_t j = 0; j < 40; ++j)
      for (int64_t i = 0; i < 20; ++i) mask.data<uint8_t>()[mask.index(i, j, k)] = 1;
  IsoSurfaceOptions o;
  o.mask = &mask;
  const Mesh half = extractOrFail(v, 0.0, o);
  requireClosedOriented(half, 2);
  const double full = 4.0 / 3.0 * kPiTest * 12.0 * 12.0 * 12.0;
  CHECK(enclosedVolumeMm3(half) == Approx(0.5 * full).epsilon(0.03));
}

TEST_CASE("iso-surface input errors are reported", "[mc][errors]") {
  CHECK_FALSE(extractIsoSurface(Volume(), 0.0).ok());
  const Volume v = sampleField(Dims3{8, 8, 8}, Mat4(1.0), sphereField(Vec3(3.5), 2.0));
  CHECK_FALSE(extractIsoSurface(v, std::nan("")).ok());
  auto m = Volume::create(Dims3{4, 4, 4}, VoxelType::UInt8, Mat4(1.0));
  REQUIRE(m.ok());
  IsoSurfaceOptions o;
  o.mask = &m.value();
  CHECK_FALSE(extractIsoSurface(v, 0.0, o).ok());
  // Nothing inside: a valid empty mesh.
  auto empty = extractIsoSurface(v, 100.0);
  REQUIRE(empty.ok());
  CHECK(empty->empty());
}

// Taubin smoothing, decimation and mesh files on marching-cubes spheres and tori.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/mesh_topology.h"
#include "implicit_shapes.h"
#include "io/mesh_io.h"
#include "segmentation/marching_cubes.h"
#include "segmentation/mesh_decimation.h"
#include "segmentation/mesh_smoothing.h"
#include "support/test_paths.h"

using namespace af;
using namespace af::seg;
using namespace af::seg::test;

namespace {

Mesh binarySphere(double r) {
  // A binary (staircase) sphere: the case smoothing is for.
  const Volume field = sampleField(Dims3{48, 48, 48}, Mat4(1.0), sphereField(Vec3(23.5, 23.2, 23.7), r));
  auto created = Volume::create(field.dims(), VoxelType::UInt8, Mat4(1.0));
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.data<uint8_t>()[i] = field.data<float>()[i] >= 0.0f ? 1 : 0;
  auto mesh = extractIsoSurface(v, 0.5);
  REQUIRE(mesh.ok());
  return std::move(mesh).value();
}

Mesh torusMesh() {
  const Volume v = sampleField(Dims3{64, 64, 28}, Mat4(1.0), torusField(Vec3(31.5, 31.2, 13.6), 20.0, 8.0));
  auto mesh = extractIsoSurface(v, 0.0);
  REQUIRE(mesh.ok());
  return std::move(mesh).value();
}

}  // namespace

TEST_CASE("Taubin smoothing removes the staircase without shrinking", "[smoothing]") {
  const double r = 18.0;
  Mesh m = binarySphere(r);
  const double before = enclosedVolumeMm3(m), exact = 4.0 / 3.0 * kPiTest * r * r * r;
  auto radialSpread = [&](const Mesh& mesh) {  // RMS distance from the best-fit radius
    double sum = 0.0, sum2 = 0.0;
    for (const glm::vec3& p : mesh.positionsMm) {
      const double d = glm::length(Vec3(p) - Vec3(23.5, 23.2, 23.7));
      sum += d;
      sum2 += d * d;
    }
    const double n = double(mesh.vertexCount()), mean = sum / n;
    return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  };
  const double spreadBefore = radialSpread(m);
  TaubinOptions o;
  o.iterations = 20;
  REQUIRE(taubinSmooth(m, o).ok());
  CHECK(radialSpread(m) < 0.6 * spreadBefore);
  CHECK(enclosedVolumeMm3(m) == Approx(before).epsilon(0.02));
  CHECK(enclosedVolumeMm3(m) == Approx(exact).epsilon(0.03));
  CHECK(analyzeTopology(m).consistentlyOriented());
  o.mu = 0.1;
  CHECK_FALSE(taubinSmooth(m, o).ok());
}

TEST_CASE("decimation meets the budget and keeps the surface closed, manifold and its genus", "[decimation]") {
  for (int64_t euler : {2, 0}) {
    Mesh m = euler == 2 ? binarySphere(18.0) : torusMesh();
    TaubinOptions so;
    REQUIRE(taubinSmooth(m, so).ok());
    const double volume = enclosedVolumeMm3(m);
    const int64_t budget = int64_t(m.triangleCount() / 10);
    DecimationOptions o;
    o.maxTriangles = budget;
    auto stats = decimateToBudget(m, o);
    REQUIRE(stats.ok());
    CHECK(stats->budgetReached);
    CHECK(int64_t(m.triangleCount()) <= budget);
    const MeshTopology t = analyzeTopology(m);
    CHECK(t.consistentlyOriented());
    CHECK(t.unreferencedVertices == 0);
    CHECK(t.eulerCharacteristic == euler);
    CHECK(t.components == 1);
    CHECK(enclosedVolumeMm3(m) == Approx(volume).epsilon(0.02));
    CHECK(m.normals.size() == m.positionsMm.size());
  }
  Mesh m = binarySphere(10.0);
  DecimationOptions bad;
  bad.maxTriangles = 2;
  CHECK_FALSE(decimateToBudget(m, bad).ok());
}

TEST_CASE("meshes are written as PLY, STL and OBJ", "[mesh_io]") {
  const Mesh m = torusMesh();
  const std::string dir = af::test::makeTempDir("seg_mesh_io");
  REQUIRE(io::writeMesh(m, dir + "/torus.ply").ok());
  auto back = io::readPly(dir + "/torus.ply");
  REQUIRE(back.ok());
  CHECK(identicalMeshes(m, *back));

  REQUIRE(io::writeMesh(m, dir + "/torus.stl").ok());
  std::ifstream stl(dir + "/torus.stl", std::ios::binary | std::ios::ate);
  CHECK(int64_t(stl.tellg()) == 84 + 50 * int64_t(m.triangleCount()));

  REQUIRE(io::writeMesh(m, dir + "/torus.OBJ").ok());
  std::ifstream obj(dir + "/torus.OBJ");
  std::string line;
  int64_t v = 0, vn = 0, f = 0;
  while (std::getline(obj, line)) {
    v += line.rfind("v ", 0) == 0;
    vn += line.rfind("vn ", 0) == 0;
    f += line.rfind("f ", 0) == 0;
  }
  CHECK(v == int64_t(m.vertexCount()));
  CHECK(vn == int64_t(m.vertexCount()));
  CHECK(f == int64_t(m.triangleCount()));

  CHECK_FALSE(io::writeMesh(m, dir + "/torus.vtk").ok());
  const auto missing = io::writeMesh(m, dir + "/no/such/folder/torus.ply");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("torus.ply") != std::string::npos);
  Mesh broken = m;
  broken.indices[0] = uint32_t(m.vertexCount());
  CHECK_FALSE(io::writeMesh(broken, dir + "/broken.ply").ok());
}

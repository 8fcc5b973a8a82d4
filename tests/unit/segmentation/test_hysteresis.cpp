#include <catch2/catch.hpp>

#include <array>
#include <initializer_list>

#include "segmentation/connected_components.h"
#include "segmentation/hysteresis.h"

using namespace af;
using namespace af::seg;

namespace {

Volume line(std::initializer_list<std::array<int, 4>> voxels) {  // (i, j, k, value) on 0
  auto created = Volume::create(Dims3{12, 10, 8}, VoxelType::UInt8, Mat4(1.0));
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  for (const auto& x : voxels) v.setStored(v.index(x[0], x[1], x[2]), x[3]);
  return v;
}

int64_t labelAt(const HysteresisResult& r, int i, int j, int k) {
  return r.labels.data<uint8_t>()[r.labels.index(i, j, k)];
}

}  // namespace

TEST_CASE("hysteresis keeps weak voxels only when connected to a sure voxel", "[hysteresis]") {
  // Seed at (2,2,2); weak chain along x; an isolated weak voxel; a weak voxel touching the
  // chain only by a corner, one only by an edge.
  const Volume v = line({{2, 2, 2, 200}, {3, 2, 2, 100}, {4, 2, 2, 100}, {8, 8, 6, 100}, {5, 3, 3, 100}, {5, 1, 2, 100}});
  HysteresisOptions o;
  o.lower = 50;
  o.upper = 150;
  auto r26 = hysteresisSegment(v, o);
  REQUIRE(r26.ok());
  CHECK(r26->seedVoxels == 1);
  CHECK(labelAt(*r26, 4, 2, 2) == 1);
  CHECK(labelAt(*r26, 8, 8, 6) == 0);
  CHECK(labelAt(*r26, 5, 3, 3) == 1);  // corner neighbour
  CHECK(labelAt(*r26, 5, 1, 2) == 1);  // edge neighbour
  CHECK(r26->vesselVoxels == 5);
  CHECK(r26->labels.worldFromVoxel() == v.worldFromVoxel());

  o.connectivity = Connectivity::Edges18;
  auto r18 = hysteresisSegment(v, o);
  REQUIRE(r18.ok());
  CHECK(labelAt(*r18, 5, 3, 3) == 0);
  CHECK(labelAt(*r18, 5, 1, 2) == 1);
  o.connectivity = Connectivity::Faces6;
  auto r6 = hysteresisSegment(v, o);
  REQUIRE(r6.ok());
  CHECK(r6->vesselVoxels == 3);
}

TEST_CASE("small components are removed on request", "[hysteresis]") {
  const Volume v = line({{1, 1, 1, 200}, {2, 1, 1, 200}, {3, 1, 1, 200}, {9, 8, 6, 200}});
  HysteresisOptions o;
  o.lower = 50;
  o.upper = 150;
  o.minComponentVoxels = 2;
  auto r = hysteresisSegment(v, o);
  REQUIRE(r.ok());
  CHECK(r->vesselVoxels == 3);
  CHECK(r->components == 1);
  CHECK(r->removedComponents == 1);
  CHECK(labelAt(*r, 9, 8, 6) == 0);
  auto cc = connectedComponents(r->labels, Connectivity::Corners26);
  REQUIRE(cc.ok());
  CHECK(cc->count() == 1);
  CHECK(cc->sizes[0] == 3);
}

TEST_CASE("hysteresis gives the same labels for any thread count", "[hysteresis][determinism]") {
  auto created = Volume::create(Dims3{70, 50, 40}, VoxelType::Int16, Mat4(1.0), 2.0, -100.0);
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  uint32_t s = 11;
  for (int64_t i = 0; i < v.voxelCount(); ++i) {
    s = s * 1664525u + 1013904223u;
    v.data<int16_t>()[i] = int16_t((s >> 20) % 300);
  }
  HysteresisOptions o;
  o.lower = 2.0 * 150 - 100;
  o.upper = 2.0 * 290 - 100;
  o.threads = 1;
  auto a = hysteresisSegment(v, o);
  o.threads = 4;
  auto b = hysteresisSegment(v, o);
  REQUIRE((a.ok() && b.ok()));
  CHECK(a->labels.bytes() == b->labels.bytes());
  CHECK(a->vesselVoxels > 0);
}

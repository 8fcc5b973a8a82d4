#include <catch2/catch.hpp>

#include <limits>

#include "sim/phantom.h"
#include "sim/tissue.h"

using namespace af;
using namespace af::sim;

namespace {

std::string rejection(const PhantomOptions& o) {
  const Status s = validatePhantomOptions(o);
  if (s.ok()) return "";
  CHECK(s.error().code == ErrorCode::InvalidArgument);
  return s.error().message;
}

bool mentions(const std::string& message, const std::string& word) {
  return message.find(word) != std::string::npos;
}

}  // namespace

TEST_CASE("phantom grids match the seed and keep the field of view at any size", "[sim][grid]") {
  const PhantomGrid angio = phantomGrid(PhantomKind::Angio, 0).value();
  CHECK(angio.dims == Dims3{256, 256, 256});
  CHECK(angio.spacingMm.x == Approx(0.8));
  CHECK(angio.spacingMm.z == Approx(0.8));
  const PhantomGrid ct = phantomGrid(PhantomKind::Ct, 0).value();
  CHECK(ct.dims == Dims3{256, 256, 198});
  CHECK(ct.spacingMm.x == Approx(0.9));
  CHECK(ct.spacingMm.y == Approx(0.9));
  CHECK(ct.spacingMm.z == Approx(1.0));
  const PhantomGrid mr = phantomGrid(PhantomKind::Mr, 256).value();
  CHECK(mr.dims == Dims3{256, 256, 198});
  CHECK(mr.spacingMm.x == Approx(0.9375));
  CHECK(mr.spacingMm.z == Approx(1.0));

  for (int size : {16, 64, 100, 1024}) {
    for (PhantomKind kind : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr}) {
      const PhantomGrid g = phantomGrid(kind, size).value();
      const PhantomGrid seed = phantomGrid(kind, 0).value();
      CHECK(g.dims.x == size);
      CHECK(g.dims.y == size);
      for (int a = 0; a < 3; ++a) CHECK(g.spacingMm[a] * double(g.dims[a]) == Approx(seed.fieldOfViewMm[a]));
    }
  }
  CHECK(phantomGrid(PhantomKind::Ct, 64).value().dims.z == 50);  // 198 / 256 * 64 = 49.5
}

TEST_CASE("the phantom grid is centred on the origin offset", "[sim][grid]") {
  const PhantomGrid g = phantomGrid(PhantomKind::Ct, 64).value();
  const Vec3 offset(10.0, -2000.0, 35.5);
  const Mat4 m = phantomWorldFromVoxel(g, offset);
  const Vec3 mid = 0.5 * Vec3(double(g.dims.x - 1), double(g.dims.y - 1), double(g.dims.z - 1));
  const Vec3 c = transformPoint(m, mid);
  CHECK(c.x == Approx(offset.x));
  CHECK(c.y == Approx(offset.y));
  CHECK(c.z == Approx(offset.z));
  CHECK(transformVector(m, Vec3(1, 0, 0)).x == Approx(g.spacingMm.x));
}

TEST_CASE("default phantom options are valid", "[sim][options]") {
  CHECK(rejection(PhantomOptions{}).empty());
  PhantomOptions o;
  o.kind = PhantomKind::Ct;
  o.movingFromFixed = rigidFromRotationVector(Vec3(0.3, -0.2, 0.1), Vec3(10, 20, -1200));
  o.originOffsetMm = Vec3(0, 0, -1200);
  CHECK(rejection(o).empty());
}

TEST_CASE("bad phantom options are rejected with a message naming the problem", "[sim][options]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PhantomOptions o;
  o.size = 8;
  CHECK(mentions(rejection(o), "size: 8 is outside the valid range [16, 1024]"));
  o.size = 2000;
  CHECK(mentions(rejection(o), "size: 2000 is outside the valid range [16, 1024]"));
  o.size = -1;
  CHECK(mentions(rejection(o), "size"));

  o = PhantomOptions{};
  o.movingFromFixed[3][0] = nan;
  CHECK(mentions(rejection(o), "NaN"));
  o = PhantomOptions{};
  o.movingFromFixed = glm::scale(Mat4(1.0), Vec3(1.1, 1.0, 1.0));
  CHECK(mentions(rejection(o), "not rigid"));
  o.movingFromFixed = glm::scale(Mat4(1.0), Vec3(-1.0, 1.0, 1.0));
  CHECK(mentions(rejection(o), "reflection"));
  o.movingFromFixed = Mat4(1.0);
  o.movingFromFixed[0][3] = 0.01;  // projective row
  CHECK(mentions(rejection(o), "not affine"));

  o = PhantomOptions{};
  o.originOffsetMm = Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0);
  CHECK(mentions(rejection(o), "origin offset"));
  o = PhantomOptions{};
  o.noiseSigma = nan;
  CHECK(mentions(rejection(o), "noise sigma"));
  o = PhantomOptions{};
  o.biasFieldFraction = 0.8;
  CHECK(mentions(rejection(o), "bias field"));
  o = PhantomOptions{};
  o.threads = -3;
  CHECK(mentions(rejection(o), "thread count"));
  o = PhantomOptions{};
  o.kind = PhantomKind(7);
  CHECK(mentions(rejection(o), "kind"));

  o = PhantomOptions{};
  o.size = 4;
  const auto r = generatePhantom(o);
  REQUIRE_FALSE(r.ok());
  CHECK(mentions(r.error().message, "size: 4 is outside the valid range [16, 1024] voxels"));
}

TEST_CASE("the smallest size generates for every kind", "[sim][grid]") {
  for (PhantomKind kind : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr}) {
    PhantomOptions o;
    o.kind = kind;
    o.size = kMinPhantomSize;
    const auto ph = generatePhantom(o);
    REQUIRE(ph.ok());
    CHECK(ph->volume.dims().x == 16);
    CHECK(ph->volume.dims().z == (kind == PhantomKind::Angio ? 16 : 12));
    CHECK(ph->volume.valueRange().max > ph->volume.valueRange().min);
    CHECK(tissueAtVoxel(*ph, Vec3(0.0)) == Tissue::Air);
  }
}

#include <catch2/catch.hpp>

#include <cmath>

#include "segmentation/hysteresis.h"
#include "segmentation/thresholds.h"
#include "segmentation/vessel_pipeline.h"

using namespace af;
using namespace af::seg;

namespace {

uint32_t nextRandom(uint32_t& s) { return s = s * 1664525u + 1013904223u; }
double gaussian(uint32_t& s) {  // Box-Muller
  const double u = (double(nextRandom(s) >> 8) + 0.5) / double(1u << 24), v = double(nextRandom(s) >> 8) / double(1u << 24);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979 * v);
}

// Tissue 200, a bone slab 1300 and a tube of contrast 2500 crossing it, noise sigma 40.
Volume syntheticAngio(bool withVessel, double noise = 40.0) {
  auto created = Volume::create(Dims3{64, 64, 48}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel(Vec3(0.5), Vec3(0.0)));
  REQUIRE(created.ok());
  Volume v = std::move(created).value();
  uint32_t seed = 7;
  for (int64_t k = 0; k < 48; ++k)
    for (int64_t j = 0; j < 64; ++j)
      for (int64_t i = 0; i < 64; ++i) {
        double value = 200.0;
        if (k >= 30 && k < 38) value = 1300.0;
        const double d = std::hypot(double(i) - 31.5, double(j) - 30.2);
        if (withVessel && d < 5.0) value = 2500.0;
        v.setStored(v.index(i, j, k), value + noise * gaussian(seed));
      }
  return v;
}

}  // namespace

TEST_CASE("automatic thresholds sit between bone and contrast", "[thresholds]") {
  const Volume v = syntheticAngio(true);
  auto t = automaticThresholds(v);
  REQUIRE(t.ok());
  CHECK(t->noiseSigma == Approx(40.0).epsilon(0.1));
  CHECK(t->vesselValue == Approx(2500.0).margin(40.0));
  CHECK(t->tissueModeFound);
  CHECK(t->tissueValue == Approx(1300.0).margin(40.0));
  CHECK(t->lower > 1300.0 + 2.5 * 40.0);  // bone noise must not percolate
  CHECK(t->lower < t->upper);
  CHECK(t->upper < 2500.0 - 3.0 * 40.0);  // the contrast mode is sure vessel

  // The bone slab is pierced by the vessel but not segmented.
  auto seg = segmentVessels(v, {});
  REQUIRE(seg.ok());
  const double tubeVoxels = 3.14159265358979 * 25.0 * 48.0;
  CHECK(double(seg->hysteresis.vesselVoxels) == Approx(tubeVoxels).epsilon(0.08));
}

TEST_CASE("bad volumes and thresholds give clear errors and no mesh", "[thresholds][errors]") {
  SECTION("empty") {
    auto r = segmentVessels(Volume(), {});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("empty") != std::string::npos);
  }
  SECTION("constant") {
    auto v = Volume::create(Dims3{16, 16, 16}, VoxelType::Int16, Mat4(1.0));
    REQUIRE(v.ok());
    std::fill(v->bytes().begin(), v->bytes().end(), uint8_t(3));
    auto r = segmentVessels(*v, {});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("constant") != std::string::npos);
  }
  SECTION("no vessels: tissue and noise only") {
    auto noBone = Volume::create(Dims3{48, 48, 48}, VoxelType::Float32, Mat4(1.0));
    REQUIRE(noBone.ok());
    uint32_t seed = 3;
    for (int64_t i = 0; i < noBone->voxelCount(); ++i) noBone->data<float>()[i] = float(100.0 + 10.0 * gaussian(seed));
    auto r = segmentVessels(*noBone, {});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("no vessels") != std::string::npos);
  }
  SECTION("thresholds in the wrong order") {
    const Volume v = syntheticAngio(true);
    VesselSegmentationOptions o;
    o.lower = 2000.0;
    o.upper = 1500.0;
    auto r = segmentVessels(v, o);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("wrong order") != std::string::npos);
    HysteresisOptions h;
    h.lower = 2000.0;
    h.upper = 1500.0;
    CHECK_FALSE(hysteresisSegment(v, h).ok());
  }
  SECTION("an upper threshold above every voxel") {
    const Volume v = syntheticAngio(true);
    VesselSegmentationOptions o;
    o.lower = 1500.0;
    o.upper = 60000.0;
    auto r = segmentVessels(v, o);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("no vessels") != std::string::npos);
  }
}

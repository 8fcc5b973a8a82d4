#include "sim_test_helpers.h"

#include "core/sampling.h"

using namespace af;
using namespace af::sim;
using af::sim::test::cleanOptions;
using af::sim::test::makePhantom;

namespace {

const Mat4 kMovingFromFixed = rigidFromRotationVector(Vec3(0.08, -0.05, 0.12), Vec3(6.0, -9.0, 4.0));

// Centroid, in the volume's own world, of the voxels showing exactly `valuePhysical`.
Vec3 centroidOfValue(const Volume& v, double valuePhysical, int64_t& count) {
  Vec3 sum(0.0);
  count = 0;
  const Dims3 d = v.dims();
  for (int64_t k = 0; k < d.z; ++k)
    for (int64_t j = 0; j < d.y; ++j)
      for (int64_t i = 0; i < d.x; ++i)
        if (v.valueAt(i, j, k) == valuePhysical) sum += test::voxelCenterWorld(v, i, j, k), ++count;
  return count ? sum / double(count) : Vec3(std::nan(""));
}

}  // namespace

TEST_CASE("CT and MR grids, types and rescale follow the documented defaults", "[sim][ct][mr]") {
  const Phantom ct = makePhantom(cleanOptions(PhantomKind::Ct, 64));
  CHECK(ct.volume.dims() == Dims3{64, 64, 50});
  CHECK(ct.volume.type() == VoxelType::Int16);
  CHECK(ct.volume.rescaleIntercept() == -1024.0);
  CHECK(ct.volume.spacingMm().x == Approx(3.6));
  CHECK(ct.volume.spacingMm().z == Approx(198.0 / 50.0));
  CHECK(ct.vesselMask.voxelCount() == 0);
  CHECK(ct.volume.valueRange().min == Approx(-1000.0));
  const Phantom mr = makePhantom(cleanOptions(PhantomKind::Mr, 64));
  CHECK(mr.volume.type() == VoxelType::UInt16);
  CHECK(mr.volume.spacingMm().x == Approx(3.75));
}

TEST_CASE("hard-edged phantoms show exactly the tissue value of tissueAt at every voxel centre", "[sim][ct][mr]") {
  for (PhantomKind kind : {PhantomKind::Angio, PhantomKind::Ct, PhantomKind::Mr}) {
    INFO(phantomKindName(kind));
    PhantomOptions o = cleanOptions(kind, 40);
    o.antiAlias = false;
    o.movingFromFixed = kMovingFromFixed;
    o.originOffsetMm = Vec3(4.0, 5.0, -6.0);
    const Phantom ph = makePhantom(o);
    const ModalityContrast& c = modalityContrast(kind);
    const Dims3 d = ph.volume.dims();
    for (int64_t k = 0; k < d.z; ++k)
      for (int64_t j = 0; j < d.y; ++j)
        for (int64_t i = 0; i < d.x; ++i) {
          const Vec3 movingWorld = test::voxelCenterWorld(ph.volume, i, j, k);
          const Vec3 fixed = transformPoint(glm::inverse(kMovingFromFixed), movingWorld);
          REQUIRE(ph.volume.valueAt(i, j, k) == c.value(tissueAt(ph.anatomy, fixed)));
        }
  }
}

TEST_CASE("CT intensities are plausible Hounsfield units", "[sim][ct]") {
  PhantomOptions o = cleanOptions(PhantomKind::Ct, 128);
  o.antiAlias = false;
  const Phantom ct = makePhantom(o);
  const HeadGeometry& h = ct.anatomy.head;
  CHECK(test::valueNearest(ct.volume, Vec3(100.0, 0.0, 0.0)) == -1000.0);
  CHECK(test::valueNearest(ct.volume, h.tumour.centerMm) == 70.0);
  CHECK(test::valueNearest(ct.volume, h.ventricleLeft.centerMm) == 5.0);
  CHECK(test::valueNearest(ct.volume, Vec3(0.0, 0.0, -76.2)) == 1000.0);  // diploe on the -z axis
  const auto& c = modalityContrast(PhantomKind::Ct);
  CHECK(c.value(Tissue::GreyMatter) > c.value(Tissue::WhiteMatter));
  CHECK(c.value(Tissue::CorticalBone) >= 1000.0);
  CHECK(c.value(Tissue::CorticalBone) <= 1800.0);
}

TEST_CASE("MR shows T1-like contrast with Rician noise and an optional bias field", "[sim][mr]") {
  PhantomOptions o = cleanOptions(PhantomKind::Mr, 64);
  o.antiAlias = false;
  const Phantom mr = makePhantom(o);
  const HeadGeometry& h = mr.anatomy.head;
  const double white = test::valueNearest(mr.volume, Vec3(40.0, -30.0, 0.0));
  const double grey = test::valueNearest(mr.volume, Vec3(0.0, 0.0, 68.0));
  const double csf = test::valueNearest(mr.volume, h.ventricleRight.centerMm);
  const double scalp = test::valueNearest(mr.volume, Vec3(0.0, 0.0, 81.0));
  CHECK(white > grey);
  CHECK(grey > csf);
  CHECK(scalp > white);
  CHECK(test::valueNearest(mr.volume, h.tumour.centerMm) < white);

  o.biasFieldFraction = 0.2;
  const Phantom biased = makePhantom(o);
  const Dims3 d = mr.volume.dims();
  for (int64_t k = 0; k < d.z; k += 7)
    for (int64_t j = 0; j < d.y; j += 5)
      for (int64_t i = 0; i < d.x; i += 3) {
        const double expected =
            mr.volume.valueAt(i, j, k) * biasFieldAt(d, Vec3{double(i), double(j), double(k)}, 0.2);
        REQUIRE(biased.volume.valueAt(i, j, k) == Approx(expected).margin(0.5));
      }

  o.withNoise = true;
  o.biasFieldFraction = 0.0;
  const Phantom noisy = makePhantom(o);
  double airSum = 0.0;
  int64_t airCount = 0;
  for (int64_t n = 0; n < noisy.volume.voxelCount(); ++n)
    if (mr.volume.storedAt(n) == 0.0) airSum += noisy.volume.storedAt(n), ++airCount;
  // Rician noise on a zero signal is Rayleigh distributed: mean sigma * sqrt(pi / 2).
  REQUIRE(airCount > 1000);
  CHECK(airSum / double(airCount) == Approx(12.0 * std::sqrt(kPi / 2.0)).epsilon(0.03));
}

TEST_CASE("the tumour moves exactly as movingFromFixed predicts", "[sim][ct][transform]") {
  PhantomOptions o = cleanOptions(PhantomKind::Ct, 128);
  o.antiAlias = false;
  const Vec3 tumour = headGeometry().tumour.centerMm;
  const double tumourHu = modalityContrast(PhantomKind::Ct).value(Tissue::Tumour);
  int64_t count = 0;

  const Phantom still = makePhantom(o);
  const double voxelMm = still.volume.spacingMm().x;
  CHECK(glm::length(centroidOfValue(still.volume, tumourHu, count) - tumour) < 0.5 * voxelMm);
  CHECK(count > 500);

  o.movingFromFixed = kMovingFromFixed;
  const Phantom moved = makePhantom(o);
  CHECK(moved.movingFromFixed == kMovingFromFixed);
  CHECK(glm::length(centroidOfValue(moved.volume, tumourHu, count) - transformPoint(kMovingFromFixed, tumour)) <
        0.5 * voxelMm);

  // A header origin 1.2 m away: the head stays in view because both knobs carry the offset.
  const Vec3 far(0.0, 0.0, -1200.0);
  o.movingFromFixed = glm::translate(Mat4(1.0), far) * kMovingFromFixed;
  o.originOffsetMm = far + Vec3(3.0, -2.0, 5.0);
  const Phantom offset = makePhantom(o);
  CHECK(glm::length(centroidOfValue(offset.volume, tumourHu, count) - transformPoint(o.movingFromFixed, tumour)) <
        0.5 * voxelMm);
}

TEST_CASE("a moved CT matches the still CT at the transformed point", "[sim][ct][transform]") {
  PhantomOptions o = cleanOptions(PhantomKind::Ct, 96);
  const Phantom still = makePhantom(o);
  o.movingFromFixed = rigidFromRotationVector(Vec3(0.0, 0.0, 0.35), Vec3(0.0, 15.0, 0.0));
  const Phantom moved = makePhantom(o);
  const Mat4 fixedFromMoving = glm::inverse(o.movingFromFixed);
  // moved(v) = still(fixedFromMoving * world(v)); the opposite direction must fit worse.
  auto agreement = [&](const Mat4& guessFixedFromMoving) {
    int64_t agree = 0, total = 0;
    const Dims3 d = moved.volume.dims();
    for (int64_t k = 0; k < d.z; k += 3)
      for (int64_t j = 0; j < d.y; j += 3)
        for (int64_t i = 0; i < d.x; i += 3) {
          const Vec3 fixed = transformPoint(guessFixedFromMoving, test::voxelCenterWorld(moved.volume, i, j, k));
          const Vec3 stillVoxel = transformPoint(still.volume.voxelFromWorld(), fixed);
          if (!insideGrid(still.volume.dims(), stillVoxel)) continue;
          ++total;
          agree += std::abs(sampleTrilinear(still.volume, stillVoxel) - moved.volume.valueAt(i, j, k)) < 20.0;
        }
    return double(agree) / double(total);
  };
  const double right = agreement(fixedFromMoving), wrong = agreement(o.movingFromFixed);
  INFO("agreement " << right << " with the right mapping, " << wrong << " with its inverse");
  CHECK(right > 0.85);  // the rest are soft edges resampled at 2.4 mm
  CHECK(wrong < right - 0.1);
}

TEST_CASE("the skull's outer surface lies where movingFromFixed puts it", "[sim][ct][transform]") {
  PhantomOptions o = cleanOptions(PhantomKind::Ct, 128);
  o.movingFromFixed = kMovingFromFixed;
  const Phantom ct = makePhantom(o);
  // Walk inwards along the fixed +x axis (skull outer surface at x = 69 mm), mapped into the
  // moving world, and find the half-way crossing between scalp and cortical bone.
  const auto& c = modalityContrast(PhantomKind::Ct);
  const double level = 0.5 * (c.value(Tissue::SoftTissue) + c.value(Tissue::CorticalBone));
  double crossingX = 0.0;
  for (double x = 80.0; x > 60.0; x -= 0.05) {
    const Vec3 voxel = transformPoint(ct.volume.voxelFromWorld(), transformPoint(kMovingFromFixed, Vec3(x, 0, 0)));
    if (sampleTrilinear(ct.volume, voxel) > level) {
      crossingX = x;
      break;
    }
  }
  CHECK(crossingX == Approx(69.0).margin(ct.volume.spacingMm().x));
}

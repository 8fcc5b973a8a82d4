// Foreground masks, masked sampling and the metric over all samples (issue 15).
#include <catch2/catch.hpp>

#include <cmath>

#include "registration/cpu_metric.h"
#include "registration/foreground_mask.h"
#include "registration/joint_histogram.h"
#include "registration/sample_lattice.h"

using namespace af;
using namespace af::registration;

namespace {
// 40^3 zeros, 1 mm voxels, with a bright line along x through (20, 20): a vessel-only volume.
Volume vesselLine() {
  Volume v = Volume::create({40, 40, 40}, VoxelType::UInt16, Volume::axisAlignedWorldFromVoxel(Vec3(1.0), Vec3(0.0))).value();
  for (int64_t i = 5; i < 35; ++i) v.setStored(v.index(i, 20, 20), 1000.0);
  return v;
}
}  // namespace

TEST_CASE("A mostly empty volume gets a mask of its foreground grown by the margin", "[registration][mask]") {
  const Volume v = vesselLine();
  ForegroundMaskReport rep;
  const Volume mask = automaticForegroundMask(v, &rep, 4.0);
  REQUIRE(rep.applied);
  REQUIRE(mask.voxelCount() == v.voxelCount());
  CHECK(rep.backgroundValue == 0.0);
  CHECK(rep.foregroundFraction == Approx(30.0 / 64000.0));
  // The line and 4 voxels around it (a box, per axis): x 1..38, y and z 16..24.
  CHECK(mask.storedAt(mask.index(20, 20, 20)) == 1.0);
  CHECK(mask.storedAt(mask.index(20, 24, 16)) == 1.0);
  CHECK(mask.storedAt(mask.index(1, 20, 20)) == 1.0);
  CHECK(mask.storedAt(mask.index(20, 25, 20)) == 0.0);
  CHECK(mask.storedAt(mask.index(0, 20, 20)) == 0.0);
  CHECK(mask.storedAt(mask.index(0, 0, 0)) == 0.0);
  CHECK(maskVoxelCount(mask) == 38 * 9 * 9);
  CHECK(rep.maskFraction == Approx(38.0 * 81.0 / 64000.0));
}

TEST_CASE("A volume that is not mostly one value gets no automatic mask", "[registration][mask]") {
  Volume v = Volume::create({20, 20, 20}, VoxelType::Float32, Volume::axisAlignedWorldFromVoxel(Vec3(1.0), Vec3(0.0))).value();
  for (int64_t i = 0; i < v.voxelCount(); ++i) v.data<float>()[i] = float((i * 7919) % 101);  // no value fills half
  ForegroundMaskReport rep;
  const Volume mask = automaticForegroundMask(v, &rep);
  CHECK_FALSE(rep.applied);
  CHECK(mask.voxelCount() == 0);
  CHECK(rep.backgroundFraction < 0.5);
}

TEST_CASE("A mask file must be on the image's grid and not empty", "[registration][mask]") {
  const Volume image = vesselLine();
  Volume mask = Volume::create({40, 40, 40}, VoxelType::UInt8, image.worldFromVoxel()).value();
  auto empty = maskForImage(mask, image, "--fixed-mask 'm.nii'", "--fixed 'f.nii'");
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.error().message.find("--fixed-mask 'm.nii'") != std::string::npos);
  CHECK(empty.error().message.find("empty") != std::string::npos);

  mask.setStored(mask.index(3, 3, 3), 1.0);
  auto ok = maskForImage(mask, image, "m", "f");
  REQUIRE(ok.ok());
  CHECK(maskVoxelCount(*ok) == 1);

  Volume small = Volume::create({40, 40, 39}, VoxelType::UInt8, image.worldFromVoxel()).value();
  small.setStored(0, 1.0);
  auto wrongDims = maskForImage(small, image, "m", "f");
  REQUIRE_FALSE(wrongDims.ok());
  CHECK(wrongDims.error().message.find("40 x 40 x 39") != std::string::npos);

  Volume shifted = mask;
  shifted.setWorldFromVoxel(glm::translate(Mat4(1.0), Vec3(0.5, 0.0, 0.0)) * image.worldFromVoxel());
  auto wrongPlace = maskForImage(shifted, image, "m", "f");
  REQUIRE_FALSE(wrongPlace.ok());
  CHECK(wrongPlace.error().message.find("placement") != std::string::npos);
}

TEST_CASE("A masked level samples only the mask's voxels, and every evaluator skips the rest", "[registration][mask]") {
  const Volume v = vesselLine();
  const Volume mask = automaticForegroundMask(v);
  HistogramSpec spec;
  spec.bins = 16;
  spec.fixedRange = v.valueRange();
  spec.movingRange = v.valueRange();
  auto level = makeMetricLevel(v, v, spec, 0, 1, &mask);
  REQUIRE(level.ok());
  CHECK((*level)->masked);
  CHECK((*level)->sampleCount == maskVoxelCount(mask));
  uint64_t totals = 0;
  for (uint64_t t : (*level)->fixedBinTotals) totals += t;
  CHECK(int64_t(totals) == (*level)->sampleCount);
  CpuMetricEvaluator cpu(*level, 2);
  // Shifted by 10 mm along x: the mask's far end leaves the grid.
  auto h = cpu.histogram(glm::translate(Mat4(1.0), Vec3(10.0, 0.0, 0.0)));
  REQUIRE(h.ok());
  CHECK(h->samples == (*level)->sampleCount);
  CHECK(h->outside == 9 * 81);  // mask columns x = 30..38 land beyond the grid face at 39.5
  CHECK(h->totalWeight() == uint64_t(h->inside()) * h->weightOne);

  // A mask asks for at most 255 bins (255 marks the points it leaves out).
  spec.bins = 256;
  CHECK_FALSE(makeMetricLevel(v, v, spec, 0, 1, &mask).ok());
}

// Four fixed bins of 100 samples each. Pose 1: bins 0 and 1 meet moving bins 0 and 1 exactly,
// bins 2 and 3 meet moving values spread evenly over the four bins (the images disagree
// there). Pose 2: the same, but the disagreeing half lies outside the moving grid.
TEST_CASE("The metric over all samples does not reward pushing disagreeing samples out of the overlap",
          "[registration][metric]") {
  JointHistogram full, shrunk;
  for (JointHistogram* h : {&full, &shrunk}) {
    h->bins = 4;
    h->weightOne = 4;
    h->samples = 400;
    h->counts.assign(16, 0);
    h->counts[0 * 4 + 0] = 100 * 4;
    h->counts[1 * 4 + 1] = 100 * 4;
  }
  for (int f = 2; f < 4; ++f)
    for (int m = 0; m < 4; ++m) full.counts[size_t(f * 4 + m)] = 25 * 4;
  shrunk.outside = 200;
  const std::vector<uint64_t> totals{100, 100, 100, 100};
  for (MetricKind kind : {MetricKind::MutualInformation, MetricKind::NormalizedMutualInformation}) {
    const double plainFull = metricFromHistogram(full, kind, 0.1).value().value;
    const double plainShrunk = metricFromHistogram(shrunk, kind, 0.1).value().value;
    const double allFull = metricOverAllSamples(full, totals, kind, 0.1).value().value;
    const double allShrunk = metricOverAllSamples(shrunk, totals, kind, 0.1).value().value;
    CAPTURE(metricKindName(kind), plainFull, plainShrunk, allFull, allShrunk);
    CHECK(plainShrunk > plainFull + 0.05);      // the plain estimate prefers the smaller overlap
    CHECK(allShrunk <= allFull + 1e-12);        // over all samples it does not
    CHECK(allFull == Approx(plainFull).epsilon(1e-12));  // and with nothing outside they agree
  }
  // MI of pose 1 by hand: H(F) = ln 4, H(M) from (150, 150, 50, 50), H(F, M) from 2 x 100 + 8 x 25.
  const double hm = -2 * 0.375 * std::log(0.375) - 2 * 0.125 * std::log(0.125);
  const double hj = -2 * 0.25 * std::log(0.25) - 8 * 0.0625 * std::log(0.0625);
  CHECK(metricOverAllSamples(full, totals, MetricKind::MutualInformation, 0.1).value().value ==
        Approx(std::log(4.0) + hm - hj).epsilon(1e-12));
}

// Information measures from joint histograms with known answers, and the typed failures.
#include <catch2/catch.hpp>

#include <cmath>

#include "registration/joint_histogram.h"

using namespace af;
using namespace af::registration;

namespace {
JointHistogram histogram(int bins, int64_t samples, int64_t outside) {
  JointHistogram h;
  h.bins = bins;
  h.weightOne = 1;
  h.samples = samples;
  h.outside = outside;
  h.counts.assign(size_t(bins * bins), 0);
  return h;
}
}  // namespace

TEST_CASE("Identical images: MI is the marginal entropy and NMI is 2", "[registration]") {
  JointHistogram h = histogram(8, 800, 0);
  for (int b = 0; b < 8; ++b) h.counts[size_t(b * 8 + b)] = 100;
  auto mi = metricFromHistogram(h, MetricKind::MutualInformation, 0.1);
  auto nmi = metricFromHistogram(h, MetricKind::NormalizedMutualInformation, 0.1);
  REQUIRE(mi.ok());
  REQUIRE(nmi.ok());
  CHECK(mi->value == Approx(std::log(8.0)).epsilon(1e-12));
  CHECK(nmi->value == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("Independent images: MI is 0 and NMI is 1", "[registration]") {
  JointHistogram h = histogram(4, 0, 0);
  const int pf[4] = {1, 2, 3, 4}, pm[4] = {5, 1, 1, 3};
  for (int f = 0; f < 4; ++f)
    for (int m = 0; m < 4; ++m) {
      h.counts[size_t(f * 4 + m)] = uint64_t(pf[f] * pm[m]);
      h.samples += pf[f] * pm[m];
    }
  CHECK(metricFromHistogram(h, MetricKind::MutualInformation, 0.1)->value == Approx(0.0).margin(1e-12));
  CHECK(metricFromHistogram(h, MetricKind::NormalizedMutualInformation, 0.1)->value == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("Too little overlap, an empty histogram and a zero joint entropy are errors, never numbers",
          "[registration]") {
  JointHistogram sliver = histogram(4, 1000, 950);
  sliver.counts[0] = 30;
  sliver.counts[5] = 20;
  auto r = metricFromHistogram(sliver, MetricKind::MutualInformation, 0.1);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::NumericalFailure);
  CHECK(r.error().message.find("overlap") != std::string::npos);

  auto empty = metricFromHistogram(histogram(4, 0, 0), MetricKind::MutualInformation, 0.1);
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.error().code == ErrorCode::NumericalFailure);

  JointHistogram oneCell = histogram(4, 100, 0);
  oneCell.counts[3] = 100;
  CHECK(metricFromHistogram(oneCell, MetricKind::MutualInformation, 0.1)->value == 0.0);
  auto nmi = metricFromHistogram(oneCell, MetricKind::NormalizedMutualInformation, 0.1);
  REQUIRE_FALSE(nmi.ok());
  CHECK(nmi.error().code == ErrorCode::NumericalFailure);
}

TEST_CASE("Histogram specs reject constant volumes and bad bin counts", "[registration]") {
  HistogramSpec s;
  s.fixedRange = {0.0, 100.0};
  s.movingRange = {5.0, 5.0};
  auto constant = validateHistogramSpec(s);
  REQUIRE_FALSE(constant.ok());
  CHECK(constant.error().code == ErrorCode::NumericalFailure);
  CHECK(constant.error().message.find("constant") != std::string::npos);
  s.movingRange = {0.0, 1.0};
  CHECK(validateHistogramSpec(s).ok());
  s.bins = 2;
  CHECK(validateHistogramSpec(s).error().code == ErrorCode::InvalidArgument);
  s.bins = 300;
  CHECK(validateHistogramSpec(s).error().code == ErrorCode::InvalidArgument);
}

TEST_CASE("Sample weights have 16 fractional bits and cannot overflow the 64-bit totals", "[registration]") {
  CHECK(kMaxWeightOne == 65536);
  CHECK(weightOneForSamples(1000) == kMaxWeightOne);
  CHECK(weightOneForSamples(int64_t(1) << 24) == kMaxWeightOne);  // a full 256^3 grid
  CHECK(weightOneForSamples(int64_t(1) << 34) == 8192);
  for (int64_t n : {int64_t(12345), int64_t(1) << 20, int64_t(3) << 24, int64_t(1) << 30, int64_t(1) << 40}) {
    const uint32_t w = weightOneForSamples(n);
    REQUIRE(w > 0);
    CHECK(double(w) * double(n) < 281474976710656.0);
    CHECK((w & (w - 1)) == 0);
  }
}

TEST_CASE("Fixed bins are clamped at both ends of the range", "[registration]") {
  const ValueRange r{-1000.0, 3000.0};
  CHECK(fixedBinOf(-1000.0, r, 64) == 0);
  CHECK(fixedBinOf(3000.0, r, 64) == 63);
  CHECK(fixedBinOf(-5000.0, r, 64) == 0);
  CHECK(fixedBinOf(1000.0, r, 64) == 32);
  CHECK(fixedBinOf(std::nan(""), r, 64) == 0);
}

#include <catch2/catch.hpp>

#include "sim/anatomy.h"
#include "sim/rng.h"
#include "sim/shapes.h"

using namespace af;
using namespace af::sim;

TEST_CASE("splitmix64 reproduces the published reference stream", "[sim][rng]") {
  SplitMix64 rng(0);
  CHECK(rng.next() == 0xe220a8397b1dcdafull);
  CHECK(rng.next() == 0x6e789e6aa1b965f4ull);
  CHECK(rng.next() == 0x06c45d188009454full);
}

TEST_CASE("per-index normal noise has zero mean and unit variance", "[sim][rng]") {
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const Vec2 z = normalPairFromBits(hashIndex(7, uint64_t(i)));
    sum += z.x + z.y;
    sum2 += z.x * z.x + z.y * z.y;
  }
  CHECK(sum / (2 * n) == Approx(0.0).margin(0.01));
  CHECK(sum2 / (2 * n) == Approx(1.0).margin(0.01));
  CHECK(hashIndex(1, 5) != hashIndex(2, 5));
  CHECK(hashIndex(1, 5) != hashIndex(1, 6));
}

TEST_CASE("ellipsoid distance is exact on the axes and has the exact sign", "[sim][shapes]") {
  const Ellipsoid e{Vec3(1.0, 2.0, 3.0), Vec3(10.0, 20.0, 30.0)};
  CHECK(signedDistance(e, Vec3(13.0, 2.0, 3.0)) == Approx(2.0));
  CHECK(signedDistance(e, Vec3(1.0, 2.0, 28.0)) == Approx(-5.0));
  CHECK(signedDistance(e, Vec3(1.0, 2.0, 3.0)) == Approx(-10.0));
  CHECK(signedDistance(e, Vec3(9.0, 18.0, 3.0)) > 0.0);  // 0.8^2 + 0.8^2 > 1
  CHECK(signedDistance(e, Vec3(7.0, 14.0, 3.0)) < 0.0);  // 0.6^2 + 0.6^2 < 1
  CHECK(coverage(0.0, 1.0) == Approx(0.5));
  CHECK(coverage(-0.5, 1.0) == 1.0);
  CHECK(coverage(0.5, 1.0) == 0.0);
  CHECK(coverage(-1e-9, 0.0) == 1.0);
}

TEST_CASE("head layers lie at their documented depths along the x axis", "[sim][anatomy]") {
  const HeadGeometry& h = headGeometry();
  // Outer surface 74 mm; scalp 5, outer table 1.8, diploe 3, inner table 1.7, CSF 2, cortex 3.5.
  CHECK(headTissueAt(h, Vec3(80.0, 0, 0)) == Tissue::Air);
  CHECK(headTissueAt(h, Vec3(71.5, 0, 0)) == Tissue::SoftTissue);
  CHECK(headTissueAt(h, Vec3(68.1, 0, 0)) == Tissue::CorticalBone);
  CHECK(headTissueAt(h, Vec3(65.7, 0, 0)) == Tissue::Diploe);
  CHECK(headTissueAt(h, Vec3(63.3, 0, 0)) == Tissue::CorticalBone);
  CHECK(headTissueAt(h, Vec3(61.5, 0, 0)) == Tissue::Csf);
  CHECK(headTissueAt(h, Vec3(58.7, 0, 0)) == Tissue::GreyMatter);
  CHECK(headTissueAt(h, Vec3(40.0, 0, 0)) == Tissue::WhiteMatter);
  CHECK(headTissueAt(h, h.ventricleLeft.centerMm) == Tissue::Ventricle);
  CHECK(headTissueAt(h, h.ventricleRight.centerMm) == Tissue::Ventricle);
  CHECK(headTissueAt(h, h.tumour.centerMm) == Tissue::Tumour);
  CHECK(headTissueAt(h, h.tumour.centerMm + Vec3(11.5, 0, 0)) == Tissue::Tumour);
  CHECK(headTissueAt(h, h.tumour.centerMm + Vec3(12.5, 0, 0)) != Tissue::Tumour);
  CHECK(headTissueAt(h, Vec3(0.0, -5.0, -95.0)) == Tissue::SoftTissue);  // neck
  CHECK(headTissueAt(h, Vec3(60.0, -5.0, -95.0)) == Tissue::Air);
}

TEST_CASE("inner solids are contained in the solid the painter skips them with", "[sim][anatomy]") {
  // The painter skips the ventricles outside the white matter and the tumour outside the grey
  // matter; that is only exact if they are contained. Check on each solid's surface.
  const HeadGeometry& h = headGeometry();
  for (int t = 0; t < 64; ++t)
    for (int p = 0; p < 32; ++p) {
      const double theta = kPi * (p + 0.5) / 32.0, phi = 2.0 * kPi * t / 64.0;
      const Vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      for (const Ellipsoid* v : {&h.ventricleLeft, &h.ventricleRight})
        REQUIRE(signedDistance(h.whiteMatter, v->centerMm + n * v->semiAxesMm) < 0.0);
      REQUIRE(signedDistance(h.greyMatter, h.tumour.centerMm + n * h.tumour.semiAxesMm) < 0.0);
    }
}

TEST_CASE("tissueAt reports vessels on their centrelines and the head elsewhere", "[sim][anatomy]") {
  const Anatomy a = buildAnatomy(1);
  for (const VesselSegment& s : a.vessels.segments)
    for (const Vec3& p : s.pointsMm) REQUIRE(isVesselTissue(tissueAt(a, p)));
  CHECK(tissueAt(a, a.vessels.aneurysm.centerMm) == Tissue::Aneurysm);
  CHECK(tissueAt(a, Vec3(0.0, 0.0, 95.0)) == Tissue::Air);
  CHECK(tissueAt(a, a.head.tumour.centerMm) == Tissue::Tumour);
}

TEST_CASE("phantom kinds parse from their names", "[sim][modality]") {
  CHECK(phantomKindFromName("angio").value() == PhantomKind::Angio);
  CHECK(phantomKindFromName("ct").value() == PhantomKind::Ct);
  CHECK(phantomKindFromName("mr").value() == PhantomKind::Mr);
  const auto bad = phantomKindFromName("pet");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().code == ErrorCode::InvalidArgument);
  CHECK(bad.error().message.find("pet") != std::string::npos);
}

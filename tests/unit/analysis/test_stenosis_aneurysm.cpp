// Stenosis degree (NASCET) on a tube with a known 50 % and 70 % narrowing, aneurysm neck and
// dome on a sphere sitting on a tube, and the lumen volume of a tube-and-sphere phantom.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/vessel_analysis.h"
#include "unit/analysis/analysis_test_util.h"

using namespace af;
using namespace af::test;

namespace {

constexpr double kSpacing = 0.5;

TubePhantomSpec baseSpec(Dims3 dims, double psf, uint64_t seed) {
  TubePhantomSpec s;
  s.dims = dims;
  s.spacingMm = kSpacing;
  s.background = 100.0;
  s.lumen = 1100.0;
  s.psfSigmaVoxels = psf;
  s.noiseSigma = 30.0;
  s.seed = seed;
  return s;
}

// Radius R0 narrowed by a cosine bump: R0 (1 - k (1 + cos(pi u)) / 2), u = (x - xc) / L, |u| < 1.
// Its diameter is below the reference by more than half the narrowing for |u| < 1/2: the
// stenosis length (full width at half depth) is L whatever k.
double stenosedRadius(double x, double r0, double xc, double halfLength, double k) {
  const double u = (x - xc) / halfLength;
  return std::abs(u) >= 1.0 ? r0 : r0 * (1.0 - 0.5 * k * (1.0 + std::cos(kPi * u)));
}

}  // namespace

TEST_CASE("a tube with 50 % and 70 % stenoses reports both degrees within 5 points", "[analysis][stenosis]") {
  constexpr double r0 = 2.0, half = 4.0;
  for (double psf : {0.5, 1.0}) {
    TubePhantomSpec s = baseSpec(Dims3{130, 24, 24}, psf, 5);
    TubeSpec tube;
    for (double x = -2.0; x <= 67.0; x += 0.25) {
      tube.pointsMm.push_back(Vec3(x, 5.75, 5.75));
      double r = stenosedRadius(x, r0, 20.0, half, 0.5);
      if (r == r0) r = stenosedRadius(x, r0, 45.0, half, 0.7);
      tube.radiiMm.push_back(r);
    }
    s.tubes.push_back(tube);
    auto a = analysis::analyzeVessels(makeTubePhantom(s), {});
    REQUIRE(a.ok());
    INFO("psf " << psf << " voxels, sigma " << a->measures.psfSigmaMm << " mm, " << a->stenoses.size() << " stenoses");
    for (const analysis::Stenosis& st : a->stenoses)
      UNSCOPED_INFO("stenosis at x " << st.locationMm.x << ": " << st.degreePercent << " %, length " << st.lengthMm
                                     << " mm, min " << st.minDiameterMm << " ref " << st.referenceDiameterMm);
    REQUIRE(a->stenoses.size() == 2);
    CHECK(a->aneurysms.empty());  // the normal lumen between the stenoses is no sac
    const auto& first = a->stenoses[0].locationMm.x < a->stenoses[1].locationMm.x ? a->stenoses[0] : a->stenoses[1];
    const auto& second = &first == &a->stenoses[0] ? a->stenoses[1] : a->stenoses[0];
    CHECK(std::abs(first.locationMm.x - 20.0) < 1.0);
    CHECK(std::abs(second.locationMm.x - 45.0) < 1.0);
    CHECK(std::abs(first.degreePercent - 50.0) <= 5.0);
    CHECK(std::abs(second.degreePercent - 70.0) <= 5.0);
    CHECK(std::abs(first.lengthMm - half) <= 2.0 * kSpacing);
    CHECK(std::abs(second.lengthMm - half) <= 2.0 * kSpacing);
    // A 4 mm vessel at 0.5 mm voxels (8 voxels) is well above the resolution.
    CHECK_FALSE(first.belowResolution);
    CHECK_FALSE(second.belowResolution);
  }
}

namespace {

// One straight segment of 30 mm along `dir` with mean (and min) diameter d, narrowed by half
// over 2 mm in its middle.
analysis::Stenosis narrowedSegmentStenosis(const Vec3& dir, double d, const Mat4& worldFromVoxel, double psfSigmaMm = 0.0) {
  analysis::CentrelineGraph g;
  analysis::CentrelineSegment seg;
  analysis::VesselMeasures m;
  m.psfSigmaMm = psfSigmaMm;
  m.segments.emplace_back();
  for (int i = 0; i <= 120; ++i) {
    const double x = 0.25 * i;
    seg.pointsMm.push_back(x * dir);
    seg.radiusMm.push_back(0.5 * d);
    analysis::CrossSection cs;
    cs.meanDiameterMm = cs.minDiameterMm = cs.maxDiameterMm = std::abs(x - 15.0) <= 1.0 ? 0.5 * d : d;
    m.segments.back().push_back(cs);
  }
  seg.toNode = 1;
  g.segments.push_back(seg);
  const std::vector<analysis::Stenosis> found = analysis::findStenoses(g, m, worldFromVoxel);
  REQUIRE(found.size() == 1);
  CHECK(std::abs(found[0].degreePercent - 50.0) < 1e-9);
  CHECK(std::abs(found[0].referenceDiameterMm - d) < 1e-9);
  return found[0];
}

}  // namespace

TEST_CASE("a stenosis whose reference diameter is under 2 voxels of its normal plane or the point spread's FWHM is "
          "flagged below the resolution",
          "[analysis][stenosis]") {
  // 0.5 x 0.5 x 1 mm voxels: the normal plane of a vessel along z holds 0.5 mm voxels (2 voxels
  // = 1 mm), that of one along x 0.5 by 1 mm (rms 0.79 mm: 2 voxels = 1.58 mm).
  Mat4 w(1.0);
  w[0][0] = 0.5, w[1][1] = 0.5, w[2][2] = 1.0;
  CHECK(std::abs(analysis::voxelSizeInNormalPlaneMm(w, Vec3(0, 0, 1)) - 0.5) < 1e-12);
  CHECK(std::abs(analysis::voxelSizeInNormalPlaneMm(w, Vec3(2, 0, 0)) - std::sqrt(0.625)) < 1e-12);
  CHECK(narrowedSegmentStenosis(Vec3(0, 0, 1), 1.2, w).belowResolution == false);
  CHECK(narrowedSegmentStenosis(Vec3(1, 0, 0), 1.2, w).belowResolution == true);
  CHECK(narrowedSegmentStenosis(Vec3(1, 0, 0), 0.9, w).belowResolution == true);
  CHECK(narrowedSegmentStenosis(Vec3(1, 0, 0), 3.0, w).belowResolution == false);
  // A rotated grid: its voxel axes, not the world's, decide.
  const Mat4 rotated = glm::rotate(Mat4(1.0), 0.5 * kPi, Vec3(0, 1, 0)) * w;  // the 1 mm axis along -x
  CHECK(std::abs(analysis::voxelSizeInNormalPlaneMm(rotated, Vec3(1, 0, 0)) - 0.5) < 1e-12);
  CHECK(narrowedSegmentStenosis(Vec3(1, 0, 0), 1.2, rotated).belowResolution == false);
  // A point spread of sigma 1 mm resolves from 2.35 mm (its FWHM), whatever the voxels.
  const analysis::Stenosis blurred = narrowedSegmentStenosis(Vec3(0, 0, 1), 2.2, w, 1.0);
  CHECK(std::abs(blurred.resolutionMm - 2.3548) < 1e-3);
  CHECK(blurred.belowResolution == true);
  CHECK(narrowedSegmentStenosis(Vec3(0, 0, 1), 2.5, w, 1.0).belowResolution == false);
}

namespace {

struct AneurysmTruth {
  double neckWidth, domeHeight, domeWidth, capVolume;
};

// Sphere (radius rs, centre d above the axis along +y) on a tube of radius rt along x. The neck
// is the patch of the tube's wall inside the sphere; its least-squares plane is y = yc by
// symmetry (yc its area-weighted mean height), so the dome height is d + rs - yc, the dome
// width 2 rs (the sphere's equator lies beyond the plane), the neck width the largest distance
// across the patch's rim, and the sac volume beyond the plane the sphere's cap above yc.
AneurysmTruth aneurysmTruth(double rt, double rs, double d) {
  std::vector<Vec3> rim;
  double area = 0.0, moment = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double phi = 2.0 * kPi * (double(i) + 0.5) / 20000.0;
    const double y = rt * std::cos(phi), z = rt * std::sin(phi);
    const double x2 = rs * rs - (y - d) * (y - d) - z * z;
    if (x2 <= 0.0) continue;
    const double x = std::sqrt(x2);
    area += 2.0 * x;
    moment += 2.0 * x * y;
    if (i % 20 == 0) rim.push_back(Vec3(x, y, z)), rim.push_back(Vec3(-x, y, z));
  }
  double width = 0.0;
  for (size_t i = 0; i < rim.size(); ++i)
    for (size_t j = i + 1; j < rim.size(); ++j) width = std::max(width, glm::length(rim[i] - rim[j]));
  const double yc = moment / area;
  const double h = d + rs - yc;
  return {width, h, 2.0 * rs, kPi * h * h * (3.0 * rs - h) / 3.0};
}

}  // namespace

TEST_CASE("a sphere on a tube: neck and dome within a voxel", "[analysis][aneurysm]") {
  constexpr double rt = 2.0, rs = 3.5, d = 4.0;
  const AneurysmTruth truth = aneurysmTruth(rt, rs, d);
  for (double psf : {0.5, 1.0}) {
    TubePhantomSpec s = baseSpec(Dims3{90, 40, 30}, psf, 9);
    const Vec3 axis0(-2.0, 6.0, 7.25), axis1(47.0, 6.0, 7.25);
    s.tubes.push_back({arcPolyline(axis0, Vec3(1, 0, 0), Vec3(0, 1, 0), 49.0, 0.0, 0.5), {}});
    s.tubes.back().radiiMm.assign(s.tubes.back().pointsMm.size(), rt);
    s.spheres.push_back({Vec3(22.0, 6.0 + d, 7.25), rs});
    auto a = analysis::analyzeVessels(makeTubePhantom(s), {});
    REQUIRE(a.ok());
    INFO("psf " << psf << " voxels; truth: neck " << truth.neckWidth << " dome height " << truth.domeHeight << " width "
                << truth.domeWidth << " cap volume " << truth.capVolume);
    REQUIRE(a->aneurysms.size() == 1);
    const analysis::AneurysmMeasures& m = a->aneurysms[0];
    INFO("measured: neck " << m.neckWidthMm << " dome height " << m.domeHeightMm << " width " << m.domeWidthMm
                           << " aspect " << m.aspectRatio << " volume " << m.volumeMm3 << " normal " << m.neckNormal.x << " "
                           << m.neckNormal.y << " " << m.neckNormal.z);
    CHECK(std::abs(m.neckWidthMm - truth.neckWidth) <= kSpacing);
    CHECK(std::abs(m.domeHeightMm - truth.domeHeight) <= kSpacing);
    CHECK(std::abs(m.domeWidthMm - truth.domeWidth) <= kSpacing);
    CHECK(m.aspectRatio == Approx(truth.domeHeight / truth.neckWidth).epsilon(0.2));
    CHECK(m.volumeMm3 == Approx(truth.capVolume).epsilon(0.15));
    CHECK(m.neckNormal.y > 0.95);

    // The same sac from a seed point at the sphere's centre.
    analysis::VesselAnalysisOptions o;
    o.aneurysmSeedMm = Vec3(22.0, 6.0 + d, 7.25);
    auto seeded = analysis::analyzeVessels(makeTubePhantom(s), o);
    REQUIRE(seeded.ok());
    REQUIRE(seeded->aneurysms.size() == 1);
    CHECK(std::abs(seeded->aneurysms[0].neckWidthMm - truth.neckWidth) <= kSpacing);
    CHECK(std::abs(seeded->aneurysms[0].domeHeightMm - truth.domeHeight) <= kSpacing);
  }
}

TEST_CASE("a seed point in the parent vessel is refused with a clear message", "[analysis][aneurysm][errors]") {
  TubePhantomSpec s = baseSpec(Dims3{60, 24, 24}, 0.5, 3);
  s.tubes.push_back({arcPolyline(Vec3(-2.0, 5.75, 5.75), Vec3(1, 0, 0), Vec3(0, 1, 0), 35.0, 0.0, 0.5), {}});
  s.tubes.back().radiiMm.assign(s.tubes.back().pointsMm.size(), 2.0);
  analysis::VesselAnalysisOptions o;
  o.aneurysmSeedMm = Vec3(15.0, 5.75, 5.75);
  auto a = analysis::analyzeVessels(makeTubePhantom(s), o);
  REQUIRE_FALSE(a.ok());
  CHECK(a.error().message.find("aneurysm") != std::string::npos);
  CHECK(a.error().message.find("parent vessel") != std::string::npos);
}

TEST_CASE("the lumen volume of a tube-and-sphere phantom is within 3 %", "[analysis][volume]") {
  constexpr double rt = 3.0, rs = 4.5, d = 4.0;
  TubePhantomSpec s = baseSpec(Dims3{80, 44, 30}, 0.5, 21);
  const Vec3 a0(-10.0, 7.5, 7.25);
  s.tubes.push_back({arcPolyline(a0, Vec3(1, 0, 0), Vec3(0, 1, 0), 70.0, 0.0, 0.5), {}});
  s.tubes.back().radiiMm.assign(s.tubes.back().pointsMm.size(), rt);
  const Vec3 centre(20.0, 7.5 + d, 7.25);
  s.spheres.push_back({centre, rs});
  // Truth: the tube between the grid's outer faces (the mesh closes there) plus the sphere
  // minus their overlap (counted on a fine grid over the sphere's box).
  const double tubeLength = double(s.dims.x) * kSpacing;
  int64_t inside = 0, both = 0;
  const int n = 160;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 p = centre + rs * (Vec3(i + 0.5, j + 0.5, k + 0.5) * (2.0 / n) - Vec3(1.0));
        if (glm::length(p - centre) > rs) continue;
        ++inside;
        if (std::hypot(p.y - a0.y, p.z - a0.z) < rt) ++both;
      }
  const double sphere = 4.0 / 3.0 * kPi * rs * rs * rs;
  const double truth = kPi * rt * rt * tubeLength + sphere * (1.0 - double(both) / double(inside));
  auto a = analysis::analyzeVessels(makeTubePhantom(s), {});
  REQUIRE(a.ok());
  INFO("volume " << a->volumeMm3 << " mm3, truth " << truth);
  CHECK(a->volumeMm3 == Approx(truth).epsilon(0.03));
}

